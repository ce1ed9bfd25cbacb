"""A virtual environment with PyPI packages for the API tests (jsonschema,
openapi-spec-validator, schemathesis), made once per build directory and shared by the
tests that need it (a lock file keeps two ctest jobs from building it at once). Other tests
pass their own package list (the mesh tests: trimesh, pygltflib)."""
import fcntl
import os
import subprocess
import sys

PACKAGES = ["jsonschema", "openapi-spec-validator", "schemathesis"]


def ensure(directory, packages=PACKAGES, system_site=False):
    """Returns the venv's python, creating the venv and installing `packages` first if needed.
    `system_site`: the venv also sees the Debian packages (numpy, OpenImageIO)."""
    os.makedirs(os.path.dirname(os.path.abspath(directory)), exist_ok=True)
    python = os.path.join(directory, "bin", "python")
    done = os.path.join(directory, ".installed")
    with open(directory + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.exists(done):
            subprocess.run([sys.executable, "-m", "venv", "--clear", *(["--system-site-packages"] if system_site else []),
                            directory], check=True)
            subprocess.run([python, "-m", "pip", "install", "-q", "--disable-pip-version-check", *packages], check=True)
            open(done, "w").write(" ".join(packages) + "\n")
    return python


def reexec_in(directory, packages=PACKAGES, system_site=False):
    """Runs this script again under the venv's python (no-op when already there)."""
    python = ensure(directory, packages, system_site)
    if os.path.realpath(sys.prefix) != os.path.realpath(directory):
        os.execv(python, [python, "-B", *sys.argv])
