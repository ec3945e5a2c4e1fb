"""Finding the stylespheres module: Blender's Python ignores PYTHONPATH, so the add-on looks for it
itself, in this order:

1. the folder set in the add-on's preferences ("stylespheres module folder"),
2. the folder in the environment variable STYLESPHERES_PYTHON_DIR,
3. wherever Python already finds it (an install: `cmake --install build --prefix /usr` or the Debian
   package put it in /usr/lib/python3/dist-packages, which Debian's Blender reads),
4. the build folder of the checkout the add-on sits in (`<checkout>/build/python`), when Blender
   runs it from the repository.

A folder is taken when it holds the module (stylespheres.cpython-*.so); a module already imported
stays (Python cannot load a second copy of an extension).
"""
import glob
import importlib
import os
import sys

ENVIRONMENT = "STYLESPHERES_PYTHON_DIR"
CHECKOUT_BUILD = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "build", "python"))


def holds_module(folder):
    return bool(folder) and bool(glob.glob(os.path.join(folder, "stylespheres*.so")))


def candidates(preference_folder=""):
    """(where, folder) in the order tried; folder None for Python's own path."""
    return [("preferences", preference_folder), ("environment " + ENVIRONMENT, os.environ.get(ENVIRONMENT, "")),
            ("installed", None), ("checkout build", CHECKOUT_BUILD)]


def find(preference_folder=""):
    """The stylespheres module and where it came from, or raise ImportError saying where it looked."""
    if "stylespheres" in sys.modules:
        module = sys.modules["stylespheres"]
        return module, os.path.dirname(module.__file__)
    tried = []
    for where, folder in candidates(preference_folder):
        if folder is None:
            try:
                module = importlib.import_module("stylespheres")
                return module, os.path.dirname(module.__file__)
            except ImportError as e:
                tried.append(f"installed ({e})")
            continue
        folder = os.path.abspath(os.path.expanduser(folder)) if folder else ""
        if not holds_module(folder):
            tried.append(f"{where} ({folder or 'not set'})")
            continue
        sys.path.insert(0, folder)
        try:
            module = importlib.import_module("stylespheres")
            return module, folder
        except ImportError as e:
            sys.path.remove(folder)
            tried.append(f"{where} ({folder}: {e})")
    raise ImportError("stylespheres module not found; looked in " + "; ".join(tried) +
                      ". Build it (cmake --build build) and set its folder (build/python) in the add-on's preferences")
