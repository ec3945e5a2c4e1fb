"""A markdown table of text cells, the header left-aligned and the cells right-aligned, each column
as wide as its widest cell: the bench scripts print their medians this way (bench/process_times.py,
modules/synth/scripts/time_stages.py), to paste into the READMEs and docs/results.md."""


def print_table(head, rows):
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    print("| " + " | ".join(h.ljust(w) for h, w in zip(head, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print("| " + " | ".join(c.rjust(w) for c, w in zip(r, widths)) + " |")
