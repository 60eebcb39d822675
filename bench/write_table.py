"""One table writer for the bench scripts: the same rows as a Markdown table and a CSV file."""
import csv


def write_table(md_path, csv_path, header, rows):
    """Writes rows (lists of strings) under header to md_path and csv_path, and prints the Markdown."""
    with open(md_path, "w") as f:
        f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
        for row in rows:
            f.write("| " + " | ".join(row) + " |\n")
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    print(open(md_path).read(), end="")
