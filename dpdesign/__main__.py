"""``python -m dpdesign``: the same as the ``dpdesign`` console script."""

from dpdesign.cli import main

if __name__ == "__main__":
    main()
