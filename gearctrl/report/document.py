"""A small document model rendered to Markdown and to self-contained HTML.

The reproduction report is built as a list of blocks (headings, paragraphs, tables,
figures); the same blocks give ``report.md`` (figures linked as PNG files) and
``report.html`` (figures embedded as base64 PNG), so the two never disagree.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["Document", "Table", "fmt", "png", "png_in", "atomic_write", "check_writable"]


def atomic_write(path: str | os.PathLike[str], data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically: a temporary file in the same folder, renamed.

    A reader (or a rerun after a crash or Ctrl-C) sees the old file or the new one,
    never a half-written one; ``os.replace`` also replaces a read-only old file, whose
    stale content would otherwise stay beside new output. Text is written as UTF-8
    without newline translation.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from gearctrl.report.document import atomic_write
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = atomic_write(pathlib.Path(tmp) / "a.csv", "x,y\\n1,2\\n")
    ...     path.read_text(), sorted(p.name for p in path.parent.iterdir())
    ('x,y\\n1,2\\n', ['a.csv'])
    """
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(payload)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; a report is for reading
        os.replace(tmp, path)
    except BaseException:
        # KeyboardInterrupt included: no temporary file is left behind
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def check_writable(out_dir: str | os.PathLike[str]) -> Path:
    """Create ``out_dir`` if needed and prove a file can be written there, or raise.

    Raises
    ------
    PermissionError or OSError
        With a one-line message naming the folder, before any work is done.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from gearctrl.report.document import check_writable
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     check_writable(pathlib.Path(tmp) / "out").name
    'out'
    """
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=out, prefix=".write-test.", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise type(exc)(
            exc.errno, f"cannot write to the output folder {os.fspath(out)!r} "
            f"({exc.strerror or exc}); choose another with --out"
        ) from exc
    return out


def fmt(value: float | None, digits: int = 4, *, fixed: bool = False) -> str:
    """THE number format of the report: ``digits`` significant (or, ``fixed``, decimal).

    ``None`` (nothing detected, no value) prints ``none``, a NaN or infinity ``n/a``,
    so a table cell never shows a Python repr.

    >>> fmt(2487.5304), fmt(0.91234, 2, fixed=True), fmt(None), fmt(float("nan"))
    ('2488', '0.91', 'none', 'n/a')
    """
    if value is None:
        return "none"
    value = float(value)
    if value != value or value in (float("inf"), float("-inf")):
        return "n/a"
    return f"{value:.{digits}f}" if fixed else f"{value:.{digits}g}"


def png(fig) -> bytes:
    """The figure as PNG bytes (reproducible: no software stamp), then closed."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _render(pickled: bytes) -> bytes:
    """:func:`png` of a pickled figure, in a worker process."""
    import pickle

    import matplotlib

    matplotlib.use("Agg")  # a spawned worker starts without the report's backend
    return png(pickle.loads(pickled))


def png_in(executor):
    """:func:`png` that renders in ``executor``'s workers: returns a future of the
    bytes, which :class:`Document` waits for when it writes the figure.

    Drawing a figure (text layout above all) takes 0.2-1.6 s; the report's sections
    compute on while the workers draw. The figure travels pickled (matplotlib's own
    pickling), so the bytes are those :func:`png` gives in this process.
    """
    import pickle

    import matplotlib.pyplot as plt

    def render(fig):
        pickled = pickle.dumps(fig)
        plt.close(fig)
        return executor.submit(_render, pickled)

    return render


def _csv_cell(value: object) -> str:
    """A CSV cell: a number in full (round-trip) precision, None empty, text as is."""
    if value is None:
        return ""
    if isinstance(value, bool) or getattr(getattr(value, "dtype", None), "kind", "") == "b":
        return str(bool(value)).lower()
    if isinstance(value, int | float) or hasattr(value, "dtype"):
        number = float(value)
        return repr(int(number)) if isinstance(value, int) else repr(number)
    return str(value)


@dataclass(frozen=True)
class Table:
    """A table with a header row; cells are already formatted text.

    ``data``, when given, is what the CSV holds instead of the text cells:
    ``(header, rows)`` with one column per quantity and plain numbers (or None for an
    empty cell), so a script reads the CSV without parsing combined cells such as
    ``0.974 (paper 0.85); det 0.15``; the Markdown and HTML keep the combined text.

    >>> t = Table("t", ("indicator", "rho"), (("rms", "0.974 (paper 0.85)"),),
    ...           data=(("indicator", "rho", "rho_paper"), (("rms", 0.974, 0.85),)))
    >>> print(t.to_csv(), end="")
    indicator,rho,rho_paper
    rms,0.974,0.85
    """

    name: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""
    data: tuple[tuple[str, ...], tuple[tuple[object, ...], ...]] | None = None

    def to_csv(self) -> str:
        """The table as CSV text (LF line ends, so files are byte-reproducible)."""
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        if self.data is None:
            writer.writerow(self.header)
            writer.writerows(self.rows)
        else:
            header, rows = self.data
            writer.writerow(header)
            writer.writerows([_csv_cell(c) for c in row] for row in rows)
        return buf.getvalue()

    def to_markdown(self) -> str:
        def line(cells: tuple[str, ...]) -> str:
            return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"

        out = [line(self.header), "|" + "---|" * len(self.header)]
        out += [line(r) for r in self.rows]
        return "\n".join(out)

    def to_html(self) -> str:
        head = "".join(f"<th>{html.escape(c)}</th>" for c in self.header)
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in self.rows
        )
        return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


@dataclass
class Document:
    """Blocks of a report, written as Markdown, HTML, CSV tables and PNG figures."""

    title: str
    blocks: list[tuple[str, object]] = field(default_factory=list)
    _flushed: int = field(default=0, repr=False, compare=False)
    _written: list[Path] = field(default_factory=list, repr=False, compare=False)
    _pending: list[int] = field(default_factory=list, repr=False, compare=False)

    def heading(self, text: str, level: int = 2) -> None:
        self.blocks.append(("heading", (level, text)))

    def para(self, text: str) -> None:
        self.blocks.append(("para", text))

    def bullets(self, items: list[str]) -> None:
        self.blocks.append(("bullets", list(items)))

    def table(self, table: Table) -> None:
        self.blocks.append(("table", table))

    def figure(self, name: str, png: object, caption: str) -> None:
        """A figure: its PNG bytes, or a future of them (:func:`png_in`)."""
        self.blocks.append(("figure", (name, png, caption)))

    def _png(self, index: int, wait: bool) -> bytes | None:
        """The bytes of the figure block ``index``, kept once known; None if they are
        still being drawn and ``wait`` is false."""
        name, png, caption = self.blocks[index][1]
        if hasattr(png, "result"):
            if not (wait or png.done()):
                return None
            png = png.result()
            self.blocks[index] = ("figure", (name, png, caption))
        return png

    @property
    def tables(self) -> list[Table]:
        return [b for kind, b in self.blocks if kind == "table"]

    def to_markdown(self) -> str:
        out = [f"# {self.title}", ""]
        for kind, block in self.blocks:
            if kind == "heading":
                level, text = block
                out += ["#" * level + " " + text, ""]
            elif kind == "para":
                out += [block, ""]
            elif kind == "bullets":
                out += [f"- {item}" for item in block] + [""]
            elif kind == "table":
                if block.caption:
                    out += [f"**{block.caption}** (`{block.name}.csv`)", ""]
                out += [block.to_markdown(), ""]
            elif kind == "figure":
                name, _, caption = block
                out += [f"![{caption}]({name}.png)", "", f"*{caption}*", ""]
        return "\n".join(out)

    def to_html(self) -> str:
        parts = [
            "<!DOCTYPE html><html><head><meta charset='utf-8'>",
            f"<title>{html.escape(self.title)}</title>",
            "<style>body{font-family:sans-serif;max-width:60em;margin:auto;padding:1em}"
            "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #999;"
            "padding:2px 6px;text-align:right}img{max-width:100%}</style></head><body>",
            f"<h1>{html.escape(self.title)}</h1>",
        ]
        for kind, block in self.blocks:
            if kind == "heading":
                level, text = block
                parts.append(f"<h{level}>{html.escape(text)}</h{level}>")
            elif kind == "para":
                parts.append(f"<p>{html.escape(block)}</p>")
            elif kind == "bullets":
                items = "".join(f"<li>{html.escape(i)}</li>" for i in block)
                parts.append(f"<ul>{items}</ul>")
            elif kind == "table":
                if block.caption:
                    parts.append(f"<p><b>{html.escape(block.caption)}</b></p>")
                parts.append(block.to_html())
            elif kind == "figure":
                name, png, caption = block
                data = base64.b64encode(png).decode()  # (write() waits for every figure)
                parts.append(
                    f"<figure><img alt='{html.escape(name)}' src='data:image/png;base64,{data}'>"
                    f"<figcaption>{html.escape(caption)}</figcaption></figure>"
                )
        parts.append("</body></html>")
        return "\n".join(parts)

    def flush(self, out_dir: str | Path, *, wait: bool = False) -> list[Path]:
        """Write the CSVs and PNGs of the blocks added since the last flush (atomically).

        Called at the end of each section of the report, so an interrupted run leaves
        whole files of the sections it finished. A figure still being drawn
        (:func:`png_in`) is written by a later flush, or by this one with ``wait``.
        """
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        written = []
        for i in range(self._flushed, len(self.blocks)):
            kind, block = self.blocks[i]
            if kind == "table":
                written.append(atomic_write(out / f"{block.name}.csv", block.to_csv()))
            elif kind == "figure":
                self._pending.append(i)
        self._flushed = len(self.blocks)
        for i in list(self._pending):
            png = self._png(i, wait)
            if png is not None:
                written.append(atomic_write(out / f"{self.blocks[i][1][0]}.png", png))
                self._pending.remove(i)
        self._written += written
        return written

    def write(self, out_dir: str | Path) -> list[Path]:
        """Write report.md, report.html, one CSV per table and one PNG per figure.

        Every file is written atomically (:func:`atomic_write`). Returns every file of
        the document, those of earlier :meth:`flush` calls included.
        """
        out = Path(out_dir)
        self.flush(out, wait=True)
        for name, text in (("report.md", self.to_markdown()), ("report.html", self.to_html())):
            self._written.append(atomic_write(out / name, text))
        return list(self._written)


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
