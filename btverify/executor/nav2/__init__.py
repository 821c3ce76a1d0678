"""Nav2's control nodes and decorators (ros-navigation/navigation2,
nav2_behavior_tree/plugins/), one node per file. Each module names the source file it
follows at the main commit `MAIN_COMMIT` (BT.CPP 4) and, where Humble differs, at the
humble commit `HUMBLE_COMMIT` (BT.CPP 3.8): the last commits touching plugins/."""

MAIN_COMMIT = "d64b616421e82427bbd67414a125986b60594a52"
HUMBLE_COMMIT = "4cefd25502dff5e9fe2eae1aa5d1692c4acb689d"
