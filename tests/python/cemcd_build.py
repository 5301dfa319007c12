"""Where the tests find this checkout's build: the `cemcd` program and the
Python module cemcd (build/python), put first on sys.path so that the tests
exercise this checkout's module whatever the .pth of the last set-up names."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "build"
CEMCD = BUILD / "standalone" / "cemcd"
MODULE_DIR = BUILD / "python"
CASES = ROOT / "tests" / "cli" / "cases"

if str(MODULE_DIR) not in sys.path:
    sys.path.insert(0, str(MODULE_DIR))
