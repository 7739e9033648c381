"""The one plotting helper: matplotlib with the non-interactive Agg backend, imported only
when a figure is drawn, and figures rendered to PNG bytes (writing them is the caller's,
through :mod:`dpdesign.core.atomic`)."""

from __future__ import annotations

import io


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend (no screen needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


#: no ``Software`` text chunk: matplotlib stamps its version there by default, so a committed figure
#: would change bytes with every matplotlib release even where no pixel does
PNG_METADATA = {"Software": None}


def png_bytes(fig, bbox_tight: bool = False) -> bytes:
    """The figure as PNG (110 dpi; ``bbox_tight``: cropped to its artists; no version stamp,
    :data:`PNG_METADATA`), then closed."""
    buf = io.BytesIO()
    if bbox_tight:
        fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata=PNG_METADATA)
    else:
        fig.savefig(buf, format="png", dpi=110, metadata=PNG_METADATA)
    pyplot().close(fig)
    return buf.getvalue()
