"""Copy the benchmark tables (benchmarks/results/<name>.md), the main job's verdicts, the
methods table and the CLI vocabulary into README.md and docs/guide.md.

The files hold ``<!-- bench:NAME -->`` ... ``<!-- /bench:NAME -->`` blocks; each is replaced
by the current ``results/NAME.md`` (``NAME-ratios``: only the first table of it), so no
number in them is typed by hand; a ``<!-- reproduce:not-held -->`` block, replaced by the
verdict line of ``results/reproduce.json`` (``bench_reproduce.py``) and every claim of the
paper it did not find held, with its cause; a ``<!-- methods:table -->`` block, replaced by
the methods' records (:func:`mgc.solvers.registry.methods_table`, what ``mgc methods
--markdown`` prints); and a ``<!-- cli:vocabulary -->`` block, replaced by
:func:`mgc.cli.vocabulary.markdown_table`. ``tests/test_readme.py`` checks the generated
blocks. Usage: ``python benchmarks/update_readme.py``.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

from mgc.cli.vocabulary import markdown_table
from mgc.solvers.registry import methods_table

ROOT = Path(__file__).resolve().parents[1]
FILES = ("README.md", "docs/guide.md")


def update(readme: str, results: Path) -> str:
    def fill(match: re.Match) -> str:
        name = match.group(1)
        if name.endswith("-ratios"):  # the first table of a results file only
            text = (results / f"{name[:-len('-ratios')]}.md").read_text()
            table = re.search(r"(^\|.*?\n)(?!\|)", text, re.S | re.M).group(1).strip()
        else:
            table = (results / f"{name}.md").read_text().strip()
        return f"<!-- bench:{name} -->\n{table}\n<!-- /bench:{name} -->"

    readme = re.sub(r"<!-- bench:([\w-]+) -->.*?<!-- /bench:\1 -->", fill, readme, flags=re.S)
    readme = _block(readme, "reproduce:not-held", not_held(results / "reproduce.json"))
    return update_methods(readme)


def not_held(path: Path) -> str:
    """The quick report's verdict line and each claim of the paper it did not find held
    (``NOT held`` or ``undecided``), with its cause, from ``bench_reproduce.py``'s record
    of what ``mgc reproduce`` printed."""
    first = json.loads(path.read_text())["first"]
    lines = [f"> {first['verdict']}", ""]
    for line in first["output"]:
        m = re.match(r"\s+(NOT held|undecided) \(paper\): (.*?) \[([^]]+)\](?: -- (.*))?$", line)
        if m:
            verdict, claim, section, cause = m.groups()
            lines.append(f"* **{verdict}** ({section}): {claim}. *Evidence:* {cause or 'not given'}.")
    if len(lines) == 2:
        lines.append("Every claim of the paper the quick report decides held.")
    return "\n".join(lines)


def _block(text: str, name: str, body: str) -> str:
    block = f"<!-- {name} -->\n{body}\n<!-- /{name} -->"
    return re.sub(rf"<!-- {name} -->.*?<!-- /{name} -->", lambda _: block, text, flags=re.S)


def update_methods(readme: str) -> str:
    """The text with its methods table generated from the registry's records, and its CLI
    vocabulary table from :mod:`mgc.cli.vocabulary`."""
    return _block(_block(readme, "methods:table", methods_table()), "cli:vocabulary",
                  markdown_table())


def main() -> int:
    for name in FILES:
        path = ROOT / name
        text = path.read_text()
        new = update(text, ROOT / "benchmarks" / "results")
        if new != text:
            path.write_text(new)
            print(f"{name} updated")
    return 0


if __name__ == "__main__":
    sys.exit(main())
