"""Command line (placeholder until the render command lands)."""


def main() -> None:
    raise SystemExit("not yet")
