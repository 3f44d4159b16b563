#!/usr/bin/python3
"""pbvs_plot: the project's PNG plots, drawn by matplotlib (Debian's python3-matplotlib).

usage: pbvs_plot SPEC.json
       pbvs_plot --csv FILE [--x COL] [--y COL,COL...] [--log-y] [--histogram [--bins N]]
                 [--title T] [--x-label L] [--y-label L] --out FILE.png

SPEC.json is what lib/metrics/plot.cpp writes:
  {"kind": "lines" | "histogram", "title": ..., "x_label": ..., "y_label": ..., "log_y": bool,
   "out": "x.png", "series": [{"name": ..., "x": [...], "y": [...]}],   (lines)
   "values": [...], "bins": N}                                           (histogram)
--csv re-plots a CSV a tool wrote (pbvs_evaluate's model_error.csv, pose_error.csv,
servo_error.csv, latency.csv, ...): --x defaults to the first column, --y to every other
column; --histogram draws the histogram of the --y column(s) instead (e.g. latency.csv).
Empty cells and non-finite values are skipped, and so are non-positive ones with --log-y.

Exit status: 0 written, 2 bad input (named on stderr), 1 the plot could not be written,
3 matplotlib is not installed (one line on stderr; the C++ callers then skip their plots).
The PNG is 1000 x 600 (10 x 6 in at 100 dpi).
"""

import argparse
import csv
import json
import math
import sys

MISSING_MATPLOTLIB = ("pbvs_plot: python3-matplotlib is not installed "
                      "(apt-get install python3-matplotlib); plots skipped")


class BadInput(Exception):
    pass


def _number(value, where):
    if value is None:
        return None  # a missing point
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadInput("%s: expected a number or null, received %s" % (where, json.dumps(value)))
    return float(value)


def _points(xs, ys, log_y):
    """The finite (x, y) pairs, and on a log axis only those with y > 0."""
    out_x, out_y = [], []
    for x, y in zip(xs, ys):
        if x is None or y is None or not math.isfinite(x) or not math.isfinite(y):
            continue
        if log_y and y <= 0.0:
            continue
        out_x.append(x)
        out_y.append(y)
    return out_x, out_y


def _string(spec, key, where):
    value = spec.get(key, "")
    if not isinstance(value, str):
        raise BadInput("%s: expected \"%s\" to be a string, received %s"
                       % (where, key, json.dumps(value)))
    return value


def _reject_constant(name):
    raise BadInput("%s is not JSON (write null for a missing value)" % name)


def read_spec(path):
    """The plot described by a JSON spec file, checked."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            spec = json.load(f, parse_constant=_reject_constant)
    except OSError as e:
        raise BadInput("cannot read spec '%s': %s" % (path, e.strerror or e))
    except json.JSONDecodeError as e:
        raise BadInput("%s: bad JSON: %s" % (path, e))
    except BadInput as e:
        raise BadInput("%s: %s" % (path, e))
    if not isinstance(spec, dict):
        raise BadInput("%s: expected a JSON object, received %s" % (path, type(spec).__name__))
    kind = spec.get("kind")
    if kind not in ("lines", "histogram"):
        raise BadInput("%s: expected \"kind\" \"lines\" or \"histogram\", received %s"
                       % (path, json.dumps(kind)))
    out = spec.get("out")
    if not isinstance(out, str) or not out:
        raise BadInput("%s: expected \"out\", the PNG's path, received %s"
                       % (path, json.dumps(out)))
    log_y = spec.get("log_y", False)
    if not isinstance(log_y, bool):
        raise BadInput("%s: expected \"log_y\" true or false, received %s"
                       % (path, json.dumps(log_y)))
    plot = {"kind": kind, "out": out, "log_y": log_y,
            "title": _string(spec, "title", path), "x_label": _string(spec, "x_label", path),
            "y_label": _string(spec, "y_label", path)}
    if kind == "lines":
        series = spec.get("series")
        if not isinstance(series, list):
            raise BadInput("%s: expected \"series\", a list of {\"name\", \"x\", \"y\"}, "
                           "received %s" % (path, json.dumps(series)))
        plot["series"] = []
        for i, s in enumerate(series):
            where = "%s: series %d" % (path, i)
            if not isinstance(s, dict):
                raise BadInput("%s: expected an object, received %s" % (where, json.dumps(s)))
            xs, ys = s.get("x"), s.get("y")
            if not isinstance(xs, list) or not isinstance(ys, list):
                raise BadInput("%s: expected lists \"x\" and \"y\"" % where)
            if len(xs) != len(ys):
                raise BadInput("%s: expected as many x as y, received %d x and %d y"
                               % (where, len(xs), len(ys)))
            xs = [_number(v, "%s x[%d]" % (where, k)) for k, v in enumerate(xs)]
            ys = [_number(v, "%s y[%d]" % (where, k)) for k, v in enumerate(ys)]
            x, y = _points(xs, ys, log_y)
            plot["series"].append({"name": _string(s, "name", where), "x": x, "y": y})
    else:
        values = spec.get("values")
        if not isinstance(values, list):
            raise BadInput("%s: expected \"values\", a list of numbers, received %s"
                           % (path, json.dumps(values)))
        values = [_number(v, "%s: values[%d]" % (path, k)) for k, v in enumerate(values)]
        plot["values"] = [v for v in values if v is not None and math.isfinite(v)]
        bins = spec.get("bins", 10)
        if isinstance(bins, bool) or not isinstance(bins, int) or bins < 1:
            raise BadInput("%s: expected \"bins\" a positive integer, received %s"
                           % (path, json.dumps(bins)))
        plot["bins"] = bins
        if not plot["y_label"]:
            plot["y_label"] = "count"
    return plot


def _cell(text):
    text = text.strip()
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        return text


def read_csv(args):
    """The plot of columns of a CSV file, checked."""
    try:
        with open(args.csv, newline="", encoding="utf-8", errors="replace") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise BadInput("cannot read CSV '%s': %s" % (args.csv, e.strerror or e))
    rows = [r for r in rows if r]
    if not rows:
        raise BadInput("%s: expected a header line, received an empty file" % args.csv)
    header = [h.strip() for h in rows[0]]
    data = rows[1:]
    if not data:
        raise BadInput("%s: expected data rows under the header, received none" % args.csv)

    def column(name):
        if name not in header:
            raise BadInput("%s: no column '%s' (columns: %s)"
                           % (args.csv, name, ", ".join(header)))
        index = header.index(name)
        values = []
        for line, row in enumerate(data, start=2):
            value = _cell(row[index]) if index < len(row) else None
            if isinstance(value, str):
                raise BadInput("%s line %d: column '%s' expected a number, received '%s'"
                               % (args.csv, line, name, value))
            values.append(value)
        return values

    y_names = [n.strip() for n in args.y.split(",") if n.strip()] if args.y else None
    log_y = args.log_y
    if args.histogram:
        if y_names is None:
            y_names = header
        values = []
        for name in y_names:
            values += [v for v in column(name) if v is not None and math.isfinite(v)]
        if not values:
            raise BadInput("%s: column(s) %s have no finite values"
                           % (args.csv, ", ".join(y_names)))
        return {"kind": "histogram", "out": args.out, "log_y": log_y,
                "title": args.title or "%s: %s" % (args.csv, ", ".join(y_names)),
                "x_label": args.x_label or ", ".join(y_names), "y_label": args.y_label or "count",
                "values": values, "bins": args.bins}
    x_name = args.x or header[0]
    if y_names is None:
        y_names = [h for h in header if h != x_name]
    if not y_names:
        raise BadInput("%s: expected columns to plot against '%s', received none"
                       % (args.csv, x_name))
    xs = column(x_name)
    series = []
    for name in y_names:
        x, y = _points(xs, column(name), log_y)
        if not x:
            raise BadInput("%s: column '%s' has no %s values (of %d rows)"
                           % (args.csv, name, "finite positive" if log_y else "finite",
                              len(data)))
        series.append({"name": name, "x": x, "y": y})
    return {"kind": "lines", "out": args.out, "log_y": log_y,
            "title": args.title or args.csv, "x_label": args.x_label or x_name,
            "y_label": args.y_label or (y_names[0] if len(y_names) == 1 else ""),
            "series": series}


def draw(plot):
    """Draws the checked plot into plot["out"]; exits 3 if matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.figure import Figure
    except ImportError:
        print(MISSING_MATPLOTLIB, file=sys.stderr)
        sys.exit(3)
    fig = Figure(figsize=(10, 6), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    has_data = False
    if plot["kind"] == "lines":
        for s in plot["series"]:
            has_data = has_data or bool(s["x"])
            # A lone point would be an invisible line.
            ax.plot(s["x"], s["y"], label=s["name"] or None, linewidth=1.5,
                    marker="o" if len(s["x"]) == 1 else None)
        if has_data and plot["log_y"]:
            ax.set_yscale("log")
        named = [s for s in plot["series"] if s["name"]]
        if len(named) > 1:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                      fontsize="small")
    else:
        has_data = bool(plot["values"])
        if has_data:
            ax.hist(plot["values"], bins=plot["bins"], edgecolor="white", linewidth=0.5)
            if plot["log_y"]:
                ax.set_yscale("log")
    if not has_data:
        ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center",
                color="gray", fontsize="large")
    ax.set_title(plot["title"])
    ax.set_xlabel(plot["x_label"])
    ax.set_ylabel(plot["y_label"])
    ax.grid(True, which="major", alpha=0.4)
    if plot["log_y"] and has_data:
        ax.grid(True, which="minor", axis="y", alpha=0.15)
    fig.tight_layout()
    try:
        fig.savefig(plot["out"], dpi=100)
    except OSError as e:
        print("pbvs_plot: cannot write '%s': %s" % (plot["out"], e.strerror or e), file=sys.stderr)
        sys.exit(1)


def main(argv):
    parser = argparse.ArgumentParser(
        prog="pbvs_plot", description="Draws a plot spec (JSON) or columns of a CSV as a PNG.")
    parser.add_argument("spec", nargs="?", help="a JSON plot spec (as lib/metrics/plot.cpp writes)")
    parser.add_argument("--csv", help="a CSV with a header line")
    parser.add_argument("--x", help="the x column (default: the first)")
    parser.add_argument("--y", help="comma-separated y columns (default: all but x)")
    parser.add_argument("--log-y", action="store_true", help="log y axis")
    parser.add_argument("--histogram", action="store_true", help="histogram of the --y column(s)")
    parser.add_argument("--bins", type=int, default=40, help="histogram bins (default 40)")
    parser.add_argument("--title")
    parser.add_argument("--x-label")
    parser.add_argument("--y-label")
    parser.add_argument("--out", help="the PNG to write (--csv)")
    args = parser.parse_args(argv)  # exits 2 on unknown options
    try:
        if args.csv is not None:
            if args.spec is not None:
                raise BadInput("expected a spec or --csv, received both")
            if not args.out:
                raise BadInput("--csv: expected --out FILE.png, received none")
            if args.bins < 1:
                raise BadInput("--bins: expected a positive integer, received %d" % args.bins)
            plot = read_csv(args)
        elif args.spec is not None:
            plot = read_spec(args.spec)
        else:
            raise BadInput("expected a JSON spec or --csv FILE, received neither")
    except BadInput as e:
        print("pbvs_plot: %s" % e, file=sys.stderr)
        return 2
    draw(plot)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
