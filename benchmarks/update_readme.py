"""Copy the benchmark tables (benchmarks/results/<name>.md) and the methods table into README.md.

The README holds ``<!-- bench:NAME -->`` ... ``<!-- /bench:NAME -->`` blocks; each is replaced
by the current ``results/NAME.md`` (``NAME-ratios``: only the first table of it), so no
number in the README is typed by hand; and one ``<!-- methods:table -->`` block, replaced by
the methods' records (:func:`mgc.solvers.registry.methods_table`, what ``mgc methods
--markdown`` prints; ``tests/test_readme.py`` checks it).
Usage: ``python benchmarks/update_readme.py``.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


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
    return update_methods(readme)


def update_methods(readme: str) -> str:
    """The README with its methods table generated from the registry's records."""
    from mgc.solvers.registry import methods_table

    block = f"<!-- methods:table -->\n{methods_table()}\n<!-- /methods:table -->"
    return re.sub(r"<!-- methods:table -->.*?<!-- /methods:table -->", lambda _: block, readme,
                  flags=re.S)


def main() -> int:
    path = ROOT / "README.md"
    text = path.read_text()
    new = update(text, ROOT / "benchmarks" / "results")
    if new != text:
        path.write_text(new)
        print("README.md updated")
    return 0


if __name__ == "__main__":
    sys.exit(main())
