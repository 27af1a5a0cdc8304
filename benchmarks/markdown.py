"""RESULTS.md from the sections' descriptions: a generic renderer of paragraphs, lists and tables.

A section describes its measurements as a list of blocks (:class:`Table`, :class:`Bullets`, or a
string for a paragraph); the page knows nothing of what the blocks say, so that a section's prose
lives next to the code that measures it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Table", "Bullets", "render_section", "render_page"]


@dataclass
class Table:
    """A table: column headings and rows of already formatted cells."""

    columns: list[str]
    rows: list[list[str]] = field(default_factory=list)

    def lines(self) -> list[str]:
        """The table in Markdown (pipe table), one line each."""
        return (["| " + " | ".join(self.columns) + " |", "|" + "---|" * len(self.columns)]
                + ["| " + " | ".join(row) + " |" for row in self.rows])


@dataclass
class Bullets:
    """A list: one item per entry (Markdown text)."""

    items: list[str]

    def lines(self) -> list[str]:
        """The list in Markdown, one line per item."""
        return [f"- {item}" for item in self.items]


def _block_lines(block) -> list[str]:
    if isinstance(block, str):
        return [block]
    return block.lines()


def render_section(title: str, blocks: list, stamp: dict | None = None) -> list[str]:
    """One section: its heading, when and how it was run (``stamp``), then its blocks.

    Parameters
    ----------
    title : str
        The heading.
    blocks : list
        Paragraphs (str), :class:`Bullets` and :class:`Table` in order.
    stamp : dict, optional
        ``command``, ``when`` and ``load`` (1-minute load average) of the run that measured it.

    Returns
    -------
    list of str
        The section's lines; every block is followed by a blank line.
    """
    lines = [f"## {title}", ""]
    if stamp:
        lines += [f"_`{stamp['command']}`, {stamp['when']}, load {stamp['load']:.1f}._", ""]
    for block in blocks:
        lines += [*_block_lines(block), ""]
    return lines


def render_page(title: str, intro: str, sections: list[tuple[str, list, dict | None]]) -> str:
    """The whole page: ``title``, the ``intro`` paragraph, then each (title, blocks, stamp) section."""
    lines = [f"# {title}", "", intro, ""]
    for name, blocks, stamp in sections:
        lines += render_section(name, blocks, stamp)
    return "\n".join(lines)
