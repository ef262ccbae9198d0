"""Print the commands of a README section, one per line, exactly as written there.

    python .ci/readme_commands.py README.md ["Set-up"]

A command is an indented (four spaces) line of the section ``## <heading>``; it is printed
without its indentation, otherwise as typed (quotes, comments), for a shell to run. CI runs
the set-up section's commands this way, so what the README tells a user to type is what
CI runs; tests/test_readme.py uses the same reader for the command-line section.
"""

import sys


def section_commands(text, heading):
    """The indented lines of the section ``## heading`` of markdown `text`, stripped."""
    out, inside = [], False
    for line in text.splitlines():
        if line.startswith("## "):
            inside = line[3:].strip() == heading
            continue
        if inside and line.startswith("    ") and line.strip():
            out.append(line.strip())
    return out


def main(argv):
    path = argv[1] if len(argv) > 1 else "README.md"
    heading = argv[2] if len(argv) > 2 else "Set-up"
    with open(path, encoding="utf-8") as f:
        commands = section_commands(f.read(), heading)
    if not commands:
        sys.stderr.write(f"{path}: no commands in section '## {heading}'\n")
        return 1
    print("\n".join(commands))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
