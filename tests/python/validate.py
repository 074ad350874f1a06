"""fmpy's validation of each FMU given: prints every problem and fails if there is one."""
import sys

from fmpy.validation import validate_fmu


def main(paths):
    failed = False
    for path in paths:
        problems = validate_fmu(path)
        if problems:
            failed = True
            print(f"{path}: {len(problems)} problem(s)")
            for p in problems:
                print(f"  {p}")
        else:
            print(f"{path}: no problems")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
