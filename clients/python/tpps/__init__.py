"""Python client of tpps: `tpps.Client(url)` talks to `tpps serve`; `tpps.Client()` runs the
local `tpps` binary (TPPS_BINARY or PATH) with the same API."""
from .client import Client, TppsError
from .results import Image, Intersections, MeshFile

__all__ = ["Client", "TppsError", "Image", "Intersections", "MeshFile"]
