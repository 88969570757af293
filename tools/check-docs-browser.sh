#!/bin/bash
# Render three pages of the built HTML docs (index, pair_pd_bond, the how-to) in a real
# headless browser, Debian's chromium, and check that every image of each page loaded
# (complete, with a width) and that the page has its title. Screenshots go next to the tree.
#
#   bash tools/build-docs.sh && bash tools/check-docs-browser.sh [build/doc-html]
#
# Exits 77 (skipped) when chromium is not installed (apt-get install chromium), 1 when an
# image did not load or a page did not render, 0 otherwise. ctest runs it (docs.pages_render_in_a_browser) where chromium is installed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
tree=$(cd "${1:-$here/build/doc-html}" && pwd)
browser=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
if [ -z "$browser" ]; then
  echo "check-docs-browser: chromium not installed; skipped" >&2
  exit 77
fi
shots="$tree/../doc-screenshots"
mkdir -p "$shots"
flags=(--headless --no-sandbox --disable-gpu --allow-file-access-from-files
       --virtual-time-budget=10000 --window-size=1280,2000)
fail=0
for page in index pair_pd_bond Howto_pdfrac; do
  html="$tree/$page.html"
  [ -f "$html" ] || { echo "check-docs-browser: $html missing"; fail=1; continue; }
  # a probe page loads the page in an iframe of the same origin and writes, once it has
  # loaded, one line per image: IMG-OK or IMG-FAIL with its src
  probe="$tree/.probe-$page.html"
  cat > "$probe" <<HTML
<!DOCTYPE html><html><body><pre id="r"></pre>
<iframe id="f" src="$page.html" width="1280" height="2000"></iframe>
<script>
document.getElementById('f').addEventListener('load', function () {
  var d = this.contentDocument, out = [];
  if (!d) { out.push('PAGE-FAIL no document'); }
  else {
    out.push('TITLE ' + d.title);
    var imgs = d.images;
    for (var i = 0; i < imgs.length; i++)
      out.push((imgs[i].complete && imgs[i].naturalWidth > 0 ? 'IMG-OK ' : 'IMG-FAIL ') +
               imgs[i].getAttribute('src'));
    out.push('IMAGES ' + imgs.length);
  }
  document.getElementById('r').textContent = out.join('\n');
});
</script></body></html>
HTML
  dom=$("$browser" "${flags[@]}" --dump-dom "file://$probe" 2>/dev/null || true)
  rm -f "$probe"
  "$browser" "${flags[@]}" --screenshot="$shots/$page.png" "file://$html" >/dev/null 2>&1 || true
  result=$(printf '%s\n' "$dom" | sed -n '/<pre id="r">/,/<\/pre>/p' | sed 's/<[^>]*>//g')
  title=$(printf '%s\n' "$result" | sed -n 's/^TITLE //p')
  nimg=$(printf '%s\n' "$result" | sed -n 's/^IMAGES //p')
  bad=$(printf '%s\n' "$result" | grep -c '^IMG-FAIL\|^PAGE-FAIL' || true)
  if [ -z "$title" ] || [ -z "$nimg" ]; then
    echo "check-docs-browser: $page.html did not render"; fail=1
  elif [ "$bad" -gt 0 ]; then
    echo "check-docs-browser: $page.html: $bad of $nimg images did not load"
    printf '%s\n' "$result" | grep '^IMG-FAIL\|^PAGE-FAIL' | sed 's/^/  /'; fail=1
  else
    echo "check-docs-browser: $page.html \"$title\": $nimg images loaded; screenshot $shots/$page.png"
  fi
done
exit $fail
