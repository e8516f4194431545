"""Run the command line with ``python -m pamdyn``."""

from pamdyn.cli import main

if __name__ == "__main__":  # pragma: no cover
    main()
