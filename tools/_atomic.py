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


def savefig(fig, path, **kwargs):
    """fig.savefig(path, **kwargs), the format taken from path's extension as matplotlib does."""
    fmt = kwargs.pop("format", None) or os.path.splitext(path)[1].lstrip(".").lower() or None
    replace_atomically(path, lambda tmp: fig.savefig(tmp, format=fmt, **kwargs))
