"""Regenerate what is derived from the sources: committed URDFs (defaults) and the generated
sections of every model card (scenario results; errata where the mechanism has printed terms).

    python scripts/regenerate.py          # rewrite
    python scripts/regenerate.py --check  # exit 1 if anything would change
"""
import argparse
import sys

from lagrangian_zoo import list_mechanisms, load
from lagrangian_zoo.atomic import write_text
from lagrangian_zoo.mechanisms import get
from lagrangian_zoo.model_card import card_path, replace_section, scenario_results_markdown
from lagrangian_zoo.paths import robots_dir


def generated(name: str) -> dict:
    """{path: new text} for one mechanism."""
    out = {robots_dir() / name / f"{name}.urdf": load(name).urdf}
    card = card_path(name).read_text()
    card = replace_section(card, "results", scenario_results_markdown(name))
    if get(name).printed_terms is not None:
        from lagrangian_zoo import crosscheck
        card = replace_section(card, "errata", crosscheck.errata_markdown(crosscheck.run_check(name)))
    out[card_path(name)] = card
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args(argv)
    stale = []
    for name in list_mechanisms():
        for path, text in generated(name).items():
            if not path.exists() or path.read_text() != text:
                stale.append(path)
                if not args.check:
                    write_text(path, text)
    for path in stale:
        print(("stale: " if args.check else "wrote: ") + str(path))
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":
    sys.exit(main())
