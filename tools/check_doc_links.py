#!/usr/bin/env python3
"""Check the local links of a built HTML tree (tools/build-docs.sh builds it).

Every href and src of every .html file below the tree that is not external (no scheme such
as https:, mailto:, data:) must name a file that exists in the tree, and a #fragment must be
an id (or a name) in the file it points to. External links are not followed.

    tools/check_doc_links.py build/doc-html

Prints the number of links checked and every dead one; exits 1 if any is dead.
"""
import os
import re
import sys
from html.parser import HTMLParser
from urllib.parse import unquote, urlsplit


class Page(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.links = []   # (attribute, value)
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if value is None:
                continue
            if name in ("href", "src"):
                self.links.append((tag, name, value))
            elif name == "id" or (tag == "a" and name == "name"):
                self.ids.add(value)


def parse(path, cache):
    if path not in cache:
        page = Page()
        with open(path, encoding="utf-8", errors="replace") as f:
            page.feed(f.read())
        cache[path] = page
    return cache[path]


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = os.path.abspath(argv[1])
    cache, checked, dead = {}, 0, []
    pages = sorted(os.path.join(d, f) for d, _, fs in os.walk(root) for f in fs if f.endswith(".html"))
    if not pages:
        print(f"check_doc_links: no .html files below {root}", file=sys.stderr)
        return 1
    for page_path in pages:
        for tag, attr, value in parse(page_path, cache).links:
            url = urlsplit(value)
            if url.scheme or value.startswith("//"):
                continue                      # external: not followed
            checked += 1
            target = page_path if not url.path else os.path.normpath(
                os.path.join(os.path.dirname(page_path), unquote(url.path)))
            where = f"{os.path.relpath(page_path, root)}: <{tag} {attr}=\"{value}\">"
            if not target.startswith(root):
                dead.append(f"{where} leaves the tree")
            elif os.path.isdir(target):
                if not os.path.isfile(os.path.join(target, "index.html")):
                    dead.append(f"{where} names a folder without index.html")
            elif not os.path.isfile(target):
                dead.append(f"{where} names a missing file")
            elif url.fragment and target.endswith(".html") and \
                    unquote(url.fragment) not in parse(target, cache).ids:
                dead.append(f"{where} names a missing anchor")
    print(f"check_doc_links: {checked} local links in {len(pages)} pages checked, {len(dead)} dead")
    for d in dead:
        print("  dead: " + d)
    return 1 if dead else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
