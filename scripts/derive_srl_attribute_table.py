#!/usr/bin/python3
"""Derives the population blocks of sample_data/*.json from the real SRL labels.

Run once by hand (the generator never reads ../shared at run time; the numbers are copied into the
configs):

    /usr/bin/python3 scripts/derive_srl_attribute_table.py [../shared/realdata/srl/groundtruth.txt]

Input: the SRL Human Attribute dataset's groundtruth.txt, 137 recordings of 118 humans (Linder et al.,
first seed paper, Sec. IV). Columns: id gender age unused has_glasses has_jacket has_hat unused unused
has_long_sleeves has_long_hair has_long_trousers (whitespace separated, '#' comments).

Output (JSON on stdout): under "population", the members of a config's `population` object
(paste them into sample_data/*.json): the joint attribute table in docs/design.md's names and order gender (1 = male),
long_hair, long_sleeves, long_trousers, jacket; the age histogram; glasses and hat rates per sex; and
under "check", the marginals, age means/SDs (n - 1) and the male-long_hair correlation, to compare
with the paper (Fig. 3: 68/69, jacket 20, long sleeves 60, long hair 70, long trousers 111; Sec. V-A:
rho = -0.90).
"""

import collections
import json
import math
import sys

ATTRIBUTES = ["gender", "long_hair", "long_sleeves", "long_trousers", "jacket"]
# Column index (0-based, in a data line) of each attribute other than gender.
COLUMNS = {"glasses": 4, "jacket": 5, "hat": 6, "long_sleeves": 9, "long_hair": 10,
           "long_trousers": 11}


def read_rows(path):
    rows = []
    with open(path, encoding="utf-8") as text:
        for number, line in enumerate(text, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            fields = line.split()
            if len(fields) != 12 or fields[1] not in ("male", "female"):
                sys.exit(f"{path}:{number}: expected 12 fields with gender male/female")
            row = {"id": int(fields[0]), "male": int(fields[1] == "male"), "age": int(fields[2])}
            for name, column in COLUMNS.items():
                row[name] = int(fields[column])
            rows.append(row)
    return rows


def pattern(row):
    values = [row["male"]] + [row[name] for name in ATTRIBUTES[1:]]
    return "".join(str(v) for v in values)


def correlation(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy)


def mean_sd(values):
    n = len(values)
    mean = sum(values) / n
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))


def rate(rows, name, male):
    group = [r for r in rows if r["male"] == male]
    return {"positives": sum(r[name] for r in group), "of": len(group),
            "rate": round(sum(r[name] for r in group) / len(group), 4)}


def dump(value, indent=0):
    """JSON with short objects and number lists on one line, as in sample_data/*.json."""
    pad = "  " * indent
    flat = json.dumps(value)
    numbers = isinstance(value, list) and all(isinstance(v, (int, float)) for v in value)
    if not isinstance(value, (dict, list)) or len(flat) < 90 or numbers:
        return flat
    if isinstance(value, dict):
        items = [f"{pad}  {json.dumps(k)}: {dump(v, indent + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    items = [f"{pad}  {dump(v, indent + 1)}" for v in value]
    return "[\n" + ",\n".join(items) + "\n" + pad + "]"


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "../shared/realdata/srl/groundtruth.txt"
    rows = read_rows(path)
    cells = collections.Counter(pattern(r) for r in rows)
    ages = collections.Counter(r["age"] for r in rows)
    male_ages = [r["age"] for r in rows if r["male"]]
    female_ages = [r["age"] for r in rows if not r["male"]]
    glasses = {"female": rate(rows, "glasses", 0), "male": rate(rows, "glasses", 1)}
    hat = {"female": rate(rows, "hat", 0), "male": rate(rows, "hat", 1)}
    # The members of the config's `population` object (schemas/synth_config.md), as they are.
    population = {
        "attributes": {"names": ATTRIBUTES,
                       "cells": [{"pattern": p, "count": c} for p, c in sorted(cells.items())]},
        "age": {"values": sorted(ages), "counts": [ages[a] for a in sorted(ages)]},
        "glasses": {"female": glasses["female"]["rate"], "male": glasses["male"]["rate"]},
        "hat": {"female": hat["female"]["rate"], "male": hat["male"]["rate"]},
    }
    out = {
        "population": population,
        "check": {
            "persons": len(rows),
            "male": sum(r["male"] for r in rows),
            "positives": {name: sum(r[name] for r in rows) for name in ATTRIBUTES[1:]},
            "corr_male_long_hair": round(correlation([r["male"] for r in rows],
                                                     [r["long_hair"] for r in rows]), 3),
            "age_male_mean_sd": [round(v, 1) for v in mean_sd(male_ages)],
            "age_female_mean_sd": [round(v, 1) for v in mean_sd(female_ages)],
            "glasses": glasses,
            "hat": hat,
        },
    }
    print(dump(out))


if __name__ == "__main__":
    main()
