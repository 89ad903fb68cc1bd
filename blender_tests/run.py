"""Runs the Blender tests: blender -b --factory-startup --python blender_tests/run.py

Discovers blender_tests/test_*.py, runs them with unittest, prints a line
"N passed, N failed, N skipped" and exits non-zero when anything failed
(errors and unexpected successes count as failures).
Optional arguments after "--": test name patterns (unittest -k).
"""
import os
import sys
import traceback
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main(argv):
    for path in (os.path.join(ROOT, "addon"), HERE):
        if path not in sys.path:
            sys.path.insert(0, path)
    loader = unittest.TestLoader()
    if argv:
        loader.testNamePatterns = ["*%s*" % a for a in argv]
    suite = loader.discover(HERE, pattern="test_*.py", top_level_dir=HERE)
    result = unittest.TextTestRunner(stream=sys.stdout, verbosity=2).run(suite)
    failed = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    skipped = len(result.skipped)
    passed = result.testsRun - failed - skipped - len(result.expectedFailures)
    for test, reason in result.skipped:
        print("skipped: %s: %s" % (test.id(), reason))
    print("blender tests: %d run" % result.testsRun)
    print("%d passed, %d failed, %d skipped" % (passed, failed, skipped))
    sys.stdout.flush()
    return 0 if failed == 0 and result.testsRun > 0 else 1


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    try:
        code = main(argv)
    except BaseException:  # anything escaping unittest: still fail loudly
        traceback.print_exc()
        print("0 passed, 1 failed, 0 skipped")
        code = 1
    sys.stdout.flush()
    sys.exit(code)
