"""``python -m isd_control``: the paper's Table 4 recomputed, beside the published values."""

from .paper import format_table4


def main():
    print(format_table4())


if __name__ == "__main__":
    main()
