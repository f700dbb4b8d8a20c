"""Outputs of the python tools written whole or not at all (issue 8), like host_sim's
wmm/sim/atomic_file.hpp: each file goes to NAME.part and is renamed to NAME (os.replace, one step)
only once complete, so a tool that fails or is killed midway never leaves a partial NAME; the
.part is removed on an exception."""
import os


def replace_atomically(path, write):
    """Calls write(temporary_path), then renames the temporary file to path."""
    tmp = f"{path}.part"
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def write_text(path, text):
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
    replace_atomically(path, write)


# What makes a figure differ between two runs of the same data: the SVG's <dc:date> and its random
# element ids (matplotlib salts them with a fresh uuid unless svg.hashsalt is set), and the PNG's
# "Software" text (the matplotlib version). Without them, rerunning a plot tool on the same data
# rewrites every figure byte for byte.
_STABLE_METADATA = {"svg": {"Date": None}, "png": {"Software": None}}
_SVG_HASHSALT = "wmm"


def savefig(fig, path, **kwargs):
    """fig.savefig(path, **kwargs), the format taken from path's extension as matplotlib does; SVG
    and PNG without a date, version or random ids, so the same figure gives the same bytes."""
    import matplotlib  # only the plot tools need it

    fmt = kwargs.pop("format", None) or os.path.splitext(path)[1].lstrip(".").lower() or None
    metadata = {**_STABLE_METADATA.get(fmt, {}), **kwargs.pop("metadata", {})}
    if metadata:
        kwargs["metadata"] = metadata

    def write(tmp):
        with matplotlib.rc_context({"svg.hashsalt": _SVG_HASHSALT}):
            fig.savefig(tmp, format=fmt, **kwargs)
    replace_atomically(path, write)
