"""Build the wheel, install it offline into a fresh venv and run one monitor cycle from it.

    python3 check_wheel_install.py --project <build>/python/wheel --package <build>/python/kinsweep \
        --expect <wheel name> --version <version> --data <source>/tests/data/panda \
        --forbid <source> --forbid <build>

The user's path of docs/python.md ("Install"), in a temporary directory: make_wheel.py,
`python3 -m venv --system-site-packages` (numpy from Debian), `pip install --no-index`,
then a cycle on the Panda in its ready pose from the venv's interpreter in isolated
mode (-I: no PYTHONPATH, no current directory), which must import kinsweep from the
venv and from none of the --forbid trees. The venv is made --without-pip and Debian's
pip (visible through the system site) installs into it: the same pip a venv's own copy
would be, without needing ensurepip (python3-venv) or its seconds of bootstrapping.
"""

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
SKIP = 77  # python/CMakeLists.txt: SKIP_RETURN_CODE

PROBE = r"""
import importlib.metadata, json, sys
from pathlib import Path
import kinsweep

data = Path(sys.argv[1])
model = kinsweep.load_model(data / "panda.urdf", srdf=data / "panda.srdf")
ready = {"panda_joint1": 0.0, "panda_joint2": -0.785, "panda_joint3": 0.0, "panda_joint4": -2.356,
         "panda_joint5": 0.0, "panda_joint6": 1.571, "panda_joint7": 0.785}
joints = {name: {"position": q} for name, q in ready.items()}
joints["panda_joint2"]["velocity"] = 0.4
result = kinsweep.Monitor(model).cycle({"joints": joints})
package = Path(kinsweep.__file__).parent
print(json.dumps({
    "file": str(Path(kinsweep.__file__).resolve()),
    "version": kinsweep.__version__,
    "dist_version": importlib.metadata.version("kinsweep"),
    "typed": sorted(p.name for p in package.iterdir() if p.suffix == ".pyi" or p.name == "py.typed"),
    "verdict": result.verdict,
    "min_distance": result.min_distance,
}))
"""


def run(cmd, **kwargs):
    done = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kwargs)
    if done.returncode != 0:
        sys.exit(f"check_wheel_install: '{' '.join(map(str, cmd))}' failed (exit {done.returncode}):\n"
                 f"{done.stdout}{done.stderr}")
    return done.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", type=Path, required=True)
    parser.add_argument("--package", type=Path, required=True)
    parser.add_argument("--expect", required=True, help="the wheel's file name")
    parser.add_argument("--version", required=True, help="the project's version")
    parser.add_argument("--data", type=Path, required=True, help="tests/data/panda")
    parser.add_argument("--forbid", type=Path, action="append", default=[], help="trees kinsweep must not come from")
    args = parser.parse_args()

    missing = [m for m in ["pip", "setuptools", "wheel"] if importlib.util.find_spec(m) is None]
    if missing:  # ctest reports the test as skipped (SKIP_RETURN_CODE)
        print(f"check_wheel_install: {sys.executable} lacks {', '.join(missing)} (Debian: apt-get install python3-pip)")
        sys.exit(SKIP)

    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "PIP_", "VIRTUAL_ENV"))}
    # Offline: any attempt to reach an index would hit a dead proxy and fail.
    env.update(PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INPUT="1", PIP_NO_CACHE_DIR="1",
               PYTHONDONTWRITEBYTECODE="1", http_proxy="http://127.0.0.1:9", https_proxy="http://127.0.0.1:9")
    with tempfile.TemporaryDirectory(prefix="kinsweep-install-") as tmp:
        tmp = Path(tmp)
        wheel = Path(run([sys.executable, HERE / "make_wheel.py", "--project", args.project, "--package",
                          args.package, "--wheel-dir", tmp / "dist", "--expect", args.expect],
                         env=env, cwd=tmp).strip())
        venv = tmp / "venv"
        run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv], env=env, cwd=tmp)
        python = venv / "bin" / "python"
        run([python, "-m", "pip", "install", "--no-index", wheel], env=env, cwd=tmp)
        got = json.loads(run([python, "-I", "-c", PROBE, args.data.resolve()], env=env, cwd=tmp))

        site = Path(run([python, "-I", "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"],
                        env=env, cwd=tmp).strip()).resolve()
        errors = []
        where = Path(got["file"])
        if site not in where.parents:
            errors.append(f"kinsweep imported from {where}, not from the venv's {site}")
        for tree in args.forbid:
            if tree.resolve() in where.parents:
                errors.append(f"kinsweep imported from {where}, inside {tree}")
        if got["version"] != args.version or got["dist_version"] != args.version:
            errors.append(f"version {got['version']} (metadata {got['dist_version']}), expected {args.version}")
        if got["typed"] != ["_kinsweep.pyi", "py.typed"]:
            errors.append(f"typing files {got['typed']}, expected _kinsweep.pyi and py.typed")
        if got["verdict"] != "safe" or not got["min_distance"] > 0:
            errors.append(f"cycle on the ready Panda gave {got['verdict']} at {got['min_distance']} m, expected safe")
        if errors:
            sys.exit("check_wheel_install: " + "\n  ".join(errors))
        print(f"{wheel.name}: installed into a venv, imported from {where.parent}, "
              f"cycle {got['verdict']} (min distance {got['min_distance']:.4f} m)")


if __name__ == "__main__":
    main()
