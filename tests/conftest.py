"""Suite-wide: the longest test files are collected first.

`make test` runs two workers with `--dist loadfile --no-loadscope-reorder`: files go to the
workers in collection order, one file per worker at a time. Left in directory order, a 40-minute
file that comes late starts when the other worker is nearly done and the suite waits for it
alone. First in the queue, the two longest start at once, one per worker, and the short files
fill in around them. Durations from the fresh-clone CI of bd5b6ec (2026-12-21,
docs/measurements/fresh-clone-tests.md); the order of the tests inside a file is kept.
"""
LONGEST_FIRST = (
    "tests/workflow/test_tiny_e2e.py",          # 2,285 s: the tiny study end to end (2,004 s in the CI of 75fd7fd)
    # twin + diagnosis in YADE: 1,818 s cold in the CI of 75fd7fd; since 2026-12-24 its runs are
    # kept (docs/measurements/diagnosis-ci-case) and it takes a minute where they match, but cold
    # (another math path, changed scene code) it is the longest, so it still starts early
    "tests/diagnose/test_diagnose_yade.py",
    "tests/physics/test_repose.py",             # 1,067 s: 12 repose runs
    "tests/workflow/test_sequential_resume.py",  # 682 s
    "tests/workflow/test_kill_resume.py",        # 496 s
)


def pytest_collection_modifyitems(config, items):
    rank = {path: i for i, path in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(LONGEST_FIRST)))  # stable
