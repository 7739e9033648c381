"""Committed figures carry no library version: the PNG's text chunks (PNG specification, section
11.3.4: tEXt keyword, NUL, text) hold no ``Software`` entry, so a matplotlib release that draws the
same pixels writes the same bytes."""

import struct

from dpdesign.core.plotting import png_bytes, pyplot


def _chunks(data: bytes) -> list[tuple[bytes, bytes]]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    out, i = [], 8
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        out.append((data[i + 4:i + 8], data[i + 8:i + 8 + n]))
        i += 12 + n
    return out


def test_figures_have_no_software_stamp_and_are_deterministic():
    plt = pyplot()
    for tight in (False, True):
        figs = []
        for _ in range(2):
            fig, ax = plt.subplots()
            ax.plot([0, 1, 2], [0, 1, 4])
            figs.append(png_bytes(fig, bbox_tight=tight))
        chunks = _chunks(figs[0])
        assert chunks[0][0] == b"IHDR" and chunks[-1][0] == b"IEND"
        keys = [body.split(b"\0", 1)[0] for kind, body in chunks if kind in (b"tEXt", b"iTXt", b"zTXt")]
        assert b"Software" not in keys
        assert figs[0] == figs[1]
    # the default would stamp it (so the test can fail)
    import io
    fig, ax = plt.subplots()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    assert b"Software" in [body.split(b"\0", 1)[0] for kind, body in _chunks(buf.getvalue()) if kind == b"tEXt"]
