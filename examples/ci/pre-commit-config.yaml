# .pre-commit-config.yaml of a project using btverify's hooks
repos:
  - repo: https://example.invalid/your-copy-of/btverify   # where you get btverify from
    rev: v0.1.0
    hooks:
      - id: btverify-lint
      - id: btverify-check
