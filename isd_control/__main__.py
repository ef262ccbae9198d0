"""``python -m isd_control``: the paper's Table 4 recomputed, beside the published values."""


def main():
    from .paper import format_table4
    print(format_table4())


if __name__ == "__main__":
    main()
