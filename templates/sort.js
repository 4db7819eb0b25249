// Sorts a table.sortable by the clicked column: numbers (data-sort, else the cell text) in
// numeric order, empty cells last, other text alphabetically; a second click reverses.
(function () {
  "use strict";
  function key(cell) {
    var v = cell.getAttribute("data-sort");
    return v === null ? cell.textContent.trim() : v;
  }
  function compare(a, b) {
    if (a === "" || b === "") { return (a === "") - (b === ""); }
    var x = Number(a), y = Number(b);
    if (!isNaN(x) && !isNaN(y)) { return x - y; }
    return a.localeCompare(b);
  }
  function sortBy(table, column, header) {
    var ascending = header.getAttribute("aria-sort") !== "ascending";
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (r, s) {
      var a = key(r.cells[column]), b = key(s.cells[column]);
      if (a === "" || b === "") { return compare(a, b); }
      return ascending ? compare(a, b) : compare(b, a);
    });
    rows.forEach(function (r) { body.appendChild(r); });
    Array.prototype.forEach.call(header.parentNode.cells, function (h) { h.removeAttribute("aria-sort"); });
    header.setAttribute("aria-sort", ascending ? "ascending" : "descending");
  }
  Array.prototype.forEach.call(document.querySelectorAll("table.sortable"), function (table) {
    if (!table.tHead || !table.tBodies.length) { return; }
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (header, column) {
      header.title = "Sort by this column";
      header.addEventListener("click", function () { sortBy(table, column, header); });
    });
    table.setAttribute("data-sortable", "ready");
  });
})();
// "failures only": hides the rows of the per-case requirement table that passed (screen only;
// print shows every row, those not met first).
(function () {
  "use strict";
  var box = document.getElementById("failures-only");
  var table = document.getElementById("requirement-table");
  if (!box || !table || !table.tBodies.length) { return; }
  box.addEventListener("change", function () {
    Array.prototype.forEach.call(table.tBodies[0].rows, function (r) {
      r.hidden = box.checked && r.classList.contains("pass");
    });
  });
})();
