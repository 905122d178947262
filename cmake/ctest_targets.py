#!/usr/bin/python3
"""The CMake targets that a ctest selection needs, from ctest's own test list.

    cmake/ctest_targets.py BUILD_DIR [-L REGEX] [-LE REGEX]            prints the targets
    cmake/ctest_targets.py BUILD_DIR [-L REGEX] [-LE REGEX] --check    after the build

so that `./dev.sh sanitize` builds only what `ctest -L unit -LE alloc` runs.

A built test's executables are the paths under BUILD_DIR/bin/ in its command,
ENVIRONMENT and REQUIRED_FILES (an executable's name there is its target's);
ctest -L adds the fixtures a test requires, so theirs are counted too.  A
GoogleTest executable that is not built yet has no tests, only a placeholder
<target>_NOT_BUILT without the labels wtim_add_gtest gives it: those are read
from the <target>_labels.cmake that it generates (cmake/WtimTesting.cmake).  A
placeholder whose labels cannot be known before building is built, because a
test left unbuilt would leave the selection silently instead of failing.

--check fails, naming them, if a selected test is still a placeholder or needs
an executable that does not exist, and if the selection is empty; otherwise it
prints how many tests ctest will run.  (A discovered test whose executable was
deleted has no command in the listing, so its target cannot be named before
the build: ctest fails it as "Could not find executable", and so does --check.)
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

PLACEHOLDER_SUFFIX = "_NOT_BUILT"  # gtest_discover_tests' name for a test executable not built yet
LABELS_LINE = re.compile(r'PROPERTIES LABELS "([^"]*)"')


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build_dir", type=pathlib.Path)
    parser.add_argument("-L", dest="include", default=None, help="ctest -L: a label matching REGEX")
    parser.add_argument("-LE", dest="exclude", default=None, help="ctest -LE: no label matching REGEX")
    parser.add_argument("--check", action="store_true", help="after the build: every selected test is built")
    return parser.parse_args()


def ctest_tests(build_dir, selection):
    """ctest's tests for `ctest -N <selection>`, fixtures added, with properties as a dict."""
    listing = subprocess.run(["ctest", "--test-dir", str(build_dir), "--show-only=json-v1", *selection],
                             capture_output=True, text=True, check=True).stdout
    tests = json.loads(listing)["tests"]
    for test in tests:
        test["properties"] = {p["name"]: p["value"] for p in test.get("properties", [])}
    return tests


def placeholder_target(test):
    if test.get("command") is None and test["name"].endswith(PLACEHOLDER_SUFFIX):
        return test["name"][:-len(PLACEHOLDER_SUFFIX)]
    return None


def generated_labels(test, target):
    """wtim_add_gtest's labels of an unbuilt executable, or None where it did not register it."""
    labels_file = pathlib.Path(test["properties"].get("WORKING_DIRECTORY", "")) / f"{target}_labels.cmake"
    if not labels_file.is_file():
        return None
    match = LABELS_LINE.search(labels_file.read_text())
    if match is None:
        sys.exit(f"ctest_targets: {labels_file}: no 'PROPERTIES LABELS \"...\"' (has cmake/WtimTesting.cmake changed?)")
    return match.group(1).split(";")


def is_selected(labels, include, exclude):
    """ctest's rule: some label matches -L, none matches -LE (regular expressions, searched)."""
    if include is not None and not any(re.search(include, label) for label in labels):
        return False
    return exclude is None or not any(re.search(exclude, label) for label in labels)


def unbuilt_selected(build_dir, args):
    """The targets of the placeholders that the selection needs or may need."""
    found = set()
    for test in ctest_tests(build_dir, []):
        target = placeholder_target(test)
        if target is None:
            continue
        labels = generated_labels(test, target)
        if labels is None or is_selected(labels + test["properties"].get("LABELS", []), args.include, args.exclude):
            found.add(target)
    return found


def executables(test, bin_dir):
    """The paths under bin_dir that a built test runs or reads."""
    texts = list(test.get("command") or [])
    texts += test["properties"].get("ENVIRONMENT", []) + test["properties"].get("REQUIRED_FILES", [])
    pattern = re.compile(re.escape(str(bin_dir)) + r"/[\w.+-]+")
    return {pathlib.Path(m) for text in texts for m in pattern.findall(text)}


def main():
    args = parse_args()
    build_dir = args.build_dir.resolve()
    selection = (["-L", args.include] if args.include else []) + (["-LE", args.exclude] if args.exclude else [])
    built = [t for t in ctest_tests(build_dir, selection) if placeholder_target(t) is None]
    needed = {path for test in built for path in executables(test, build_dir / "bin")}
    unbuilt = unbuilt_selected(build_dir, args)
    if not args.check:
        targets = {path.name for path in needed} | unbuilt
        print("\n".join(sorted(targets)))
        return
    problems = [f"not built, so ctest would leave their tests out: {' '.join(sorted(unbuilt))}"] if unbuilt else []
    problems += [f"{path} does not exist" for path in sorted(needed) if not path.exists()]
    homeless = [test["name"] for test in built if test.get("command") is None]
    if homeless:
        problems.append(f"ctest finds no executable for {len(homeless)} tests: {' '.join(homeless)}")
    if not built:
        problems.append(f"no test selected by ctest {' '.join(selection)}")
    if problems:
        sys.exit("ctest_targets: " + "; ".join(problems))
    print(f"ctest_targets: {len(built)} tests selected by ctest {' '.join(selection)}, all built")


if __name__ == "__main__":
    main()
