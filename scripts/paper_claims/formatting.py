"""Number and Markdown formatting shared by every section: NaN-safe means, signed
percentages, p-values, table cells, sentences."""
import math


NAN = float("nan")


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else NAN


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def num(v):
    return float(v) if is_number(v) else NAN


def pct(x, digits=1):
    return "n/a" if not is_number(x) else f"{100 * x:+.{digits}f}%"


def fmt(x, digits=3):
    if not is_number(x):
        return "-"
    if x != 0 and abs(x) < 10 ** -(digits - 1):
        return f"{x:.{digits}g}"
    return f"{x:.{digits}f}" if abs(x) < 100 else f"{x:.1f}"


def fmt_p(p):
    return "n/a" if not is_number(p) else (f"{p:.3f}" if p >= 0.001 else f"{p:.1e}")


def md_cell(text):
    return str(text).replace("|", "\\|")


def share(x, digits=1):
    """A fraction as an unsigned percentage (a reduction, a share)."""
    return f"{100 * x:.{digits}f}%" if is_number(x) else "n/a"


def sentence(text):
    """'trajectory cost: metric ...' -> 'Trajectory cost: metric ....'"""
    text = text.strip().rstrip(".")
    return text[:1].upper() + text[1:] + "." if text else ""
