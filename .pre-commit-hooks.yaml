# pre-commit hooks of btverify (https://pre-commit.com): use from a .pre-commit-config.yaml
#   - repo: <this repository>
#     rev: <tag>
#     hooks: [{id: btverify-lint}, {id: btverify-check}]
- id: btverify-lint
  name: btverify lint (BehaviorTree.CPP XML)
  description: structural checks of the behaviour-tree XML files being committed
  entry: btverify lint
  language: python
  types: [xml]
- id: btverify-check
  name: btverify check (model checking)
  description: >-
    prove the properties of the trees listed in [tool.btverify] of pyproject.toml;
    runs once per commit that touches an XML or TOML file, on all listed trees
  entry: btverify check
  language: python
  files: \.(xml|toml)$
  pass_filenames: false
