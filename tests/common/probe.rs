//! The figure probe of the browser tests: run at load in a report page, it measures every
//! figure's laid-out text boxes against its plotted line segments and writes what it found.

use std::path::Path;

use super::{chromium, stderr};

/// Run at load in the report page: for every figure, the boxes of its texts as laid out (in
/// the SVG's own units) against every segment of its plotted lines (series, baseline, limit,
/// band edge, event and dimension lines); writes the counts and the overlaps into a `pre`.
const PROBE: &str = r#"<script>
(function () {
  function hits(a, b, r) {
    var dx = b[0] - a[0], dy = b[1] - a[1], t0 = 0, t1 = 1;
    var p = [-dx, dx, -dy, dy], q = [a[0] - r.x0, r.x1 - a[0], a[1] - r.y0, r.y1 - a[1]];
    for (var i = 0; i < 4; i++) {
      if (p[i] === 0) { if (q[i] < 0) return false; continue; }
      var t = q[i] / p[i];
      if (p[i] < 0) { if (t > t1) return false; if (t > t0) t0 = t; }
      else { if (t < t0) return false; if (t < t1) t1 = t; }
    }
    return true;
  }
  var out = [], seen = [], figures = 0, texts = 0, lines = 0, hidden = 0;
  var classes = ['series', 'faint', 'limit', 'band', 'event', 'dim'];
  document.querySelectorAll('figure svg').forEach(function (svg) {
    figures++;
    var inv = svg.getScreenCTM().inverse();
    var pt = svg.createSVGPoint();
    function user(x, y) { pt.x = x; pt.y = y; return pt.matrixTransform(inv); }
    var title = svg.querySelector('text.title');
    title = title ? title.textContent : '?';
    var drawn = [], before = texts;
    svg.querySelectorAll('polyline').forEach(function (l) {
      if (classes.indexOf(l.getAttribute('class')) < 0) return;
      var pts = [];
      for (var i = 0; i < l.points.numberOfItems; i++) {
        var q = l.points.getItem(i); pts.push([q.x, q.y]);
      }
      drawn.push(pts); lines++;
    });
    svg.querySelectorAll('text').forEach(function (t) {
      if (!t.textContent.trim()) return;
      var b = t.getBoundingClientRect();
      if (b.width === 0 || b.height === 0) { hidden++; return; }
      texts++;
      var a = user(b.left, b.top), c = user(b.right, b.bottom);
      var r = { x0: Math.min(a.x, c.x), y0: Math.min(a.y, c.y),
                x1: Math.max(a.x, c.x), y1: Math.max(a.y, c.y) };
      for (var k = 0; k < drawn.length; k++) {
        var pts = drawn[k], hit = false;
        for (var i = 1; i < pts.length && !hit; i++) hit = hits(pts[i - 1], pts[i], r);
        if (hit) {
          out.push(title + ' | ' + t.textContent.trim() + ' | ' + JSON.stringify(r));
          break;
        }
      }
    });
    seen.push('measured | ' + title + ' | ' + (texts - before) + ' | ' + drawn.length);
  });
  var pre = document.createElement('pre');
  pre.id = 'figure-overlaps';
  pre.textContent = 'figures ' + figures + ' texts ' + texts + ' lines ' + lines +
    ' hidden ' + hidden + '\n' + seen.concat(out).join('\n');
  document.body.appendChild(pre);
})();
</script>"#;

/// What the probe found on a page: the totals (figures, texts, lines), each figure measured
/// (title, texts, lines), and the overlaps (`title | text | box`).
pub struct Probed {
    pub figures: usize,
    pub texts: usize,
    pub lines: usize,
    pub measured: Vec<(String, usize, usize)>,
    pub overlaps: Vec<String>,
    pub body: String,
}

impl Probed {
    /// The figures measured whose title contains `title`.
    pub fn measured(&self, title: &str) -> Vec<&(String, usize, usize)> {
        self.measured
            .iter()
            .filter(|m| m.0.contains(title))
            .collect()
    }
}

/// Loads `html` (written next to `page` with the probe) in Chromium and reads the probe's
/// findings.
pub fn probe(html: &str, page: &Path, dir: &Path) -> Probed {
    let probe = page.with_file_name("probe.html");
    std::fs::write(
        &probe,
        html.replace("</body>", &format!("{PROBE}\n</body>")),
    )
    .unwrap();
    let o = chromium(&probe, &["--window-size=1280,2000", "--dump-dom"], dir);
    let dom = String::from_utf8_lossy(&o.stdout);
    let start = dom
        .find("<pre id=\"figure-overlaps\">")
        .unwrap_or_else(|| panic!("the probe did not run: {}", stderr(&o)));
    let body = &dom[start..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</pre>").unwrap()];
    // The page's text as the DOM escapes it.
    let body = body
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let mut lines = body.lines();
    let head: Vec<usize> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let (mut measured, mut overlaps) = (Vec::new(), Vec::new());
    for l in lines.filter(|l| !l.trim().is_empty()) {
        match l.strip_prefix("measured | ") {
            Some(m) => {
                let f: Vec<&str> = m.rsplitn(3, " | ").collect();
                measured.push((
                    f[2].to_string(),
                    f[1].parse().unwrap(),
                    f[0].parse().unwrap(),
                ));
            }
            None => overlaps.push(l.to_string()),
        }
    }
    Probed {
        figures: head[0],
        texts: head[1],
        lines: head[2],
        measured,
        overlaps,
        body: body.clone(),
    }
}
