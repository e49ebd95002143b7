"""The results tables of the material-test subcommands (cdem dynamic, triaxial, confinement):
rows of {column: text} as Markdown and CSV, and a table put into a doc page between the
markers `<!-- NAME: begin -->` and `<!-- NAME: end -->`, so that the page's table is the
tool's output, never typed."""

import csv
from pathlib import Path

from .errors import InputError


def markdown_table(rows):
    """rows (dicts with the same keys, in column order) as a Markdown table."""
    if not rows:
        return ""
    head = list(rows[0])
    lines = ["| " + " | ".join(head) + " |", "| " + " | ".join("---" for _ in head) + " |"]
    lines += ["| " + " | ".join(str(row[h]) for h in head) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_csv(path, rows):
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def replace_table(doc, name, text):
    """Puts text between the markers named name in the doc page (Markdown)."""
    begin, end = f"<!-- {name}: begin -->", f"<!-- {name}: end -->"
    page = Path(doc).read_text()
    if begin not in page or end not in page:
        raise InputError(f"{doc}: no '{begin}' ... '{end}' markers")
    head, rest = page.split(begin, 1)
    _, tail = rest.split(end, 1)
    Path(doc).write_text(head + begin + "\n" + text + end + tail)


def add_doc_options(parser, default_name):
    """The --doc and --table-name options of a subcommand whose table may go into a page."""
    parser.add_argument("--doc", help="a doc page whose marked table (--table-name) is replaced "
                                      "by the results table")
    parser.add_argument("--table-name", default=default_name,
                        help="the name in the page's '<!-- NAME: begin/end -->' markers")


def publish(args, text):
    """Prints text and, with --doc, puts it into the page's marked table."""
    print(text)
    if args.doc:
        replace_table(args.doc, args.table_name, text)
        print(f"wrote the table into {args.doc} ({args.table_name})")
