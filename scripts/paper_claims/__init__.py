"""The sections of scripts/paper_summary.py (the paper's claims checked against `warmstart report`
JSON): formatting and loading helpers, paired comparisons and verdicts, one module per report
section, and cli.py, the command line that puts them together."""
