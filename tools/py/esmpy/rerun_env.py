"""The environment of every Rerun process the project starts: Rerun reads its configuration (the
analytics switch) from $XDG_CONFIG_HOME/rerun and keeps its data in $XDG_DATA_HOME/rerun, so both
point into the build folder, where tools/py/venv.py has run `rerun analytics disable`. The user's own
Rerun settings are neither read nor changed. Call apply() before importing rerun."""
import os
from pathlib import Path


def environment(build):
    home = Path(build).resolve() / "rerun"
    return {"XDG_CONFIG_HOME": str(home / "config"), "XDG_DATA_HOME": str(home / "data")}


def config_file(build):
    return Path(environment(build)["XDG_CONFIG_HOME"]) / "rerun" / "analytics.json"


def apply(build):
    """Sets the variables in this process, which its Rerun SDK and every child inherit."""
    if not config_file(build).exists():
        raise SystemExit(f"esmpy: {config_file(build)} is missing: set up the environment first "
                         "(tools/esm view does; or python3 tools/py/venv.py --build BUILD)")
    os.environ.update(environment(build))
