# .github/workflows/btverify.yml — check every tree of [tool.btverify] on each pull
# request; violations appear in the pull request through GitHub code scanning (SARIF),
# the counterexamples (JSON, HTML timeline, Groot2 .btlog) as a build artifact.
name: btverify
on: [pull_request, push]
permissions:
  contents: read
  security-events: write   # upload-sarif
jobs:
  check:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with: {python-version: "3.11"}
      - run: pip install btverify
      - name: btverify check
        run: btverify check --format sarif --output btverify.sarif --trace-dir counterexamples
      - name: upload to code scanning
        if: always()
        uses: github/codeql-action/upload-sarif@v3
        with: {sarif_file: btverify.sarif, category: btverify}
      - name: counterexamples
        if: always()
        uses: actions/upload-artifact@v4
        with: {name: counterexamples, path: counterexamples, if-no-files-found: ignore}
