"""Regenerate what is derived from the sources: committed URDFs (defaults), the generated sections
of every model card (citation, scenario results; errata where the mechanism has printed terms) and
the README's mechanism table.

    python scripts/regenerate.py          # rewrite
    python scripts/regenerate.py --check  # exit 1 if anything would change
    python scripts/regenerate.py twip     # only these mechanisms' URDFs and cards (and the README table)
"""
import argparse
import sys

from lagrangian_zoo import list_mechanisms, load
from lagrangian_zoo.atomic import write_text
from lagrangian_zoo.card_build import generated_card
from lagrangian_zoo.model_card import card_path, generated_readme
from lagrangian_zoo.paths import readme_path, robots_dir


def generated(name: str, report=None) -> dict:
    """{path: new text} for one mechanism (``report``: a cross-check report to reuse)."""
    return {robots_dir() / name / f"{name}.urdf": load(name).urdf, card_path(name): generated_card(name, report)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    parser.add_argument("names", nargs="*", metavar="NAME", help="mechanisms to regenerate (default: all)")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.names) - set(list_mechanisms()))
    if unknown:
        parser.error(f"unknown mechanism(s) {', '.join(unknown)}; known: {', '.join(list_mechanisms())}")
    stale = []
    texts = {}
    for name in args.names or list_mechanisms():
        texts.update(generated(name))
    texts[readme_path()] = generated_readme()
    for path, text in texts.items():
        if not path.exists() or path.read_text() != text:
            stale.append(path)
            if not args.check:
                write_text(path, text)
    for path in stale:
        print(("stale: " if args.check else "wrote: ") + str(path))
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":
    sys.exit(main())
