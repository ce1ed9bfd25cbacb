"""`pip install ./clients/python` works offline (into a venv that sees the Debian numpy/Pillow)
and the installed package imports. Usage: install_test.py SOURCE_DIR"""
import os
import shutil
import subprocess
import sys
import tempfile

src = os.path.abspath(os.path.join(sys.argv[1], "clients", "python"))
with tempfile.TemporaryDirectory(prefix="tpps-venv-") as d:
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", d], check=True)
    py = os.path.join(d, "bin", "python")
    copy = os.path.join(d, "src")  # pip writes build/ and egg-info beside the sources
    shutil.copytree(src, copy, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    subprocess.run([py, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "--no-index", copy],
                   check=True, cwd=d)
    out = subprocess.run([py, "-c", "import tpps, os; print(tpps.__file__)"], check=True, cwd=d,
                         capture_output=True, text=True).stdout
    assert out.startswith(d), f"imported {out!r}, not the venv's copy"
print("ok pip install")
