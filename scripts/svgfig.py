"""Shared by the docs' figure scripts (scripts/*-figures.py): write an SVG figure atomically."""
import os


def write_svg(path, width, height, body):
    """Write the SVG elements `body` (strings) as a width x height figure on white, through a temporary + rename."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
                f'font-family="sans-serif" font-size="11">\n<rect width="100%" height="100%" fill="white"/>\n')
        f.write("\n".join(body))
        f.write("\n</svg>\n")
    os.replace(tmp, path)
