"""Where the package finds the project's programs and data.

In the build tree (build/python/wtim) the programs are in build/bin and the
C++ finds the source tree's data itself.  Installed (<prefix>/lib/pythonX.Y/
dist-packages/wtim), they are <prefix>/bin and <prefix>/share/wtim, however
the tree was moved; WTIM_BIN_DIR and WTIM_DATA_DIR override both."""
import os
import pathlib
import shutil

_HERE = pathlib.Path(__file__).resolve().parent


def _prefix():
    # <prefix>/lib/pythonX.Y/dist-packages/wtim -> <prefix>
    return _HERE.parents[3] if len(_HERE.parents) > 3 else None


def locate_installed_data():
    prefix = _prefix()
    share = prefix / "share" / "wtim" if prefix is not None else None
    if share is not None and (share / "soils.toml").is_file():
        os.environ.setdefault("WTIM_DATA_DIR", str(share))


def binary(name):
    """The path of one of the project's programs (wtim, wtim-node, wtim-vehicle)."""
    candidates = []
    if os.environ.get("WTIM_BIN_DIR"):
        candidates.append(pathlib.Path(os.environ["WTIM_BIN_DIR"]) / name)
    candidates.append(_HERE.parents[1] / "bin" / name)  # build/python/wtim -> build/bin
    if _prefix() is not None:
        candidates.append(_prefix() / "bin" / name)
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return str(c)
    found = shutil.which(name)
    if found:
        return found
    raise FileNotFoundError(f"{name}: not found in {', '.join(map(str, candidates))} or on PATH "
                            "(set WTIM_BIN_DIR to the folder of the wtim programs)")


def data_file(relative):
    """A file of the project's data/ (e.g. "vehicle/rover4-slope.toml"): the
    source tree's when this is a build tree, else the installed share/wtim."""
    candidates = []
    source_dir = _HERE.parent / "source_dir.txt"  # a build tree's: written by python/CMakeLists.txt
    if source_dir.is_file():
        candidates.append(pathlib.Path(source_dir.read_text().strip()) / "data" / relative)
    if os.environ.get("WTIM_DATA_DIR"):
        candidates.append(pathlib.Path(os.environ["WTIM_DATA_DIR"]) / relative)
    if _prefix() is not None:
        candidates.append(_prefix() / "share" / "wtim" / relative)
    for c in candidates:
        if c.is_file():
            return str(c)
    raise FileNotFoundError(f"data/{relative}: not found in {', '.join(map(str, candidates))}")
