"""One table writer for the bench scripts: the same rows as a Markdown table and a CSV file."""
import csv


def write_table(md_path, csv_path, header, rows, preamble="", epilogue=""):
    """Writes rows (lists of strings) under header to md_path and csv_path, and prints the Markdown.

    preamble and epilogue (optional Markdown text) go before and after the table in md_path only; the CSV
    holds the header and the rows alone."""
    with open(md_path, "w") as f:
        if preamble:
            f.write(preamble.rstrip("\n") + "\n\n")
        f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
        for row in rows:
            f.write("| " + " | ".join(row) + " |\n")
        if epilogue:
            f.write("\n" + epilogue.rstrip("\n") + "\n")
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    print(open(md_path).read(), end="")
