# .gitlab-ci.yml job — check every tree of [tool.btverify]; GitLab shows one test case
# per (tree, property) from the JUnit report (UNKNOWN appears as skipped; the job still
# fails on it, with exit code 3, unless allow_failure lists 3).
btverify:
  image: python:3.11
  script:
    - pip install btverify
    - btverify check --format junit --output btverify-junit.xml --trace-dir counterexamples
  artifacts:
    when: always
    reports:
      junit: btverify-junit.xml
    paths: [counterexamples/]
