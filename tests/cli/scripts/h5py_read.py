#!/usr/bin/env python3
"""Reads a dustcake table with h5py, as docs/table-format.md shows, and checks what h5py returns:
string attributes are `str` (variable-length UTF-8), numbers are float64 arrays, the user block holds the
seal and its SHA-256 matches the content. Exit 77 (skipped) where h5py is not installed.
    h5py_read.py TABLE.h5"""
import hashlib
import sys

try:
    import h5py
    import numpy as np
except ImportError:
    print("h5py_read: h5py/numpy not installed: skipped")
    sys.exit(77)

path = sys.argv[1]
# --- the example of docs/table-format.md (section 2) ---
with h5py.File(path, "r") as f:
    schema = f.attrs["schema"]                      # 'porous-aggregate-table'
    material = f["material"].attrs["name"]
    rho_s = f["material"].attrs["matrix_density"]   # kg m-3
    phi = f["grid/phi"][:]
    sigma = f["properties/compressive_strength"]
    unit = sigma.attrs["units"]                     # 'Pa'
    lo, hi = sigma.attrs["valid_phi"]
    values = sigma[:]
    recipe = f["provenance/input"].asstr()[()]      # string datasets: .asstr()
    userblock = f.userblock_size
# --- checks ---
fails = []
for name, v in [("schema", schema), ("material", material), ("units", unit)]:
    if not isinstance(v, str):
        fails.append(f"{name} is {type(v).__name__}, not str")
if schema != "porous-aggregate-table":
    fails.append(f"schema = {schema!r}")
if not (isinstance(phi, np.ndarray) and phi.dtype == np.float64 and len(phi) == len(values)):
    fails.append("grid/phi is not a float64 array of the quantity's length")
if not (0 < lo < hi < 1):
    fails.append(f"valid_phi = {lo}, {hi}")
if not isinstance(recipe, str):
    fails.append("provenance/input is not a str")
if userblock != 512:
    fails.append(f"user block of {userblock} bytes, expected 512 (the seal)")
else:
    data = open(path, "rb").read()
    head = data[:512].rstrip(b"\0").decode()
    lines = head.split("\n")
    digest = hashlib.sha256(data[512:]).hexdigest()
    if lines[0] != "dustcake-seal 1" or lines[1] != "sha256 " + digest or lines[2] != f"bytes {len(data) - 512}":
        fails.append(f"seal does not match the content: {lines[:3]} vs sha256 {digest}")
if fails:
    print("h5py_read: FAIL: " + "; ".join(fails))
    sys.exit(1)
print(f"h5py_read: ok: {material} (rho_s {rho_s} kg m-3), {len(phi)} grid points, Sigma [{unit}] on "
      f"{lo}..{hi}, seal verified, h5py {h5py.__version__}")
