"""Build the kinsweep wheel from the package the CMake build assembled, offline.

    python3 make_wheel.py --project <build>/python/wheel --package <build>/python/kinsweep \
        --wheel-dir <build>/python/dist [--expect kinsweep-0.1.0-cp311-cp311-linux_x86_64.whl]

`--project` holds pyproject.toml and setup.py (written by CMake), `--package` the
package with its compiled module. Both are copied to a temporary directory, so the
build leaves nothing in the build tree but the wheel, and
`pip wheel --no-index --no-build-isolation --no-deps` runs there with the interpreter
running this script: Debian's pip, setuptools and wheel, no network. Older kinsweep
wheels in `--wheel-dir` are replaced. Prints the wheel's path.
"""

import argparse
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

# The package's files besides the compiled module (python/CMakeLists.txt assembles them).
PACKAGE_FILES = ["__init__.py", "_version.py", "_kinsweep.pyi", "py.typed"]


def fail(message):
    sys.exit(f"make_wheel: error: {message}")


def package_files(package):
    missing = [name for name in PACKAGE_FILES if not (package / name).is_file()]
    if missing:
        fail(f"package '{package}' lacks {', '.join(missing)}; build the target kinsweep_python")
    module = package / f"_kinsweep{sysconfig.get_config_var('EXT_SUFFIX')}"
    if not module.is_file():
        found = sorted(p.name for p in package.glob("_kinsweep*.so"))
        fail(f"package '{package}' has no compiled module '{module.name}' for {sys.executable} "
             f"(found: {', '.join(found) or 'none'}); build the target kinsweep_python for this interpreter")
    return [package / name for name in PACKAGE_FILES] + [module]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", type=Path, required=True, help="folder with pyproject.toml and setup.py")
    parser.add_argument("--package", type=Path, required=True, help="the assembled kinsweep package folder")
    parser.add_argument("--wheel-dir", type=Path, required=True, help="where the wheel is written")
    parser.add_argument("--expect", help="the wheel's expected file name; anything else is an error")
    args = parser.parse_args()

    files = package_files(args.package)
    for name in ["pyproject.toml", "setup.py"]:
        if not (args.project / name).is_file():
            fail(f"project folder '{args.project}' lacks {name}")

    with tempfile.TemporaryDirectory(prefix="kinsweep-wheel-") as tmp:
        stage = Path(tmp) / "src"
        (stage / "kinsweep").mkdir(parents=True)
        for name in ["pyproject.toml", "setup.py"]:
            shutil.copy2(args.project / name, stage / name)
        for f in files:
            shutil.copy2(f, stage / "kinsweep" / f.name)
        out = Path(tmp) / "dist"
        env = dict(os.environ, PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INPUT="1", PYTHONDONTWRITEBYTECODE="1")
        env.pop("PYTHONPATH", None)  # the build must see only the interpreter's own setuptools
        pip = subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-index", "--no-build-isolation",
                              "--no-deps", "--no-cache-dir", "--wheel-dir", str(out), str(stage)], env=env, cwd=tmp)
        if pip.returncode != 0:
            fail(f"'{sys.executable} -m pip wheel' failed (exit {pip.returncode}); Debian: apt-get install "
                 "python3-pip python3-setuptools python3-wheel")
        wheels = sorted(out.glob("kinsweep-*.whl"))
        if len(wheels) != 1:
            fail(f"pip wrote {[w.name for w in wheels]}, expected one kinsweep wheel")
        wheel = wheels[0]
        if args.expect and wheel.name != args.expect:
            fail(f"pip wrote '{wheel.name}', expected '{args.expect}'")
        args.wheel_dir.mkdir(parents=True, exist_ok=True)
        for old in args.wheel_dir.glob("kinsweep-*.whl"):
            old.unlink()
        target = args.wheel_dir / wheel.name
        shutil.move(str(wheel), target)
    print(target)


if __name__ == "__main__":
    main()
