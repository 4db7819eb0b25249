// Sorts a table.sortable by the clicked column: numbers (data-sort, else the cell text) in
// numeric order, empty cells last, other text alphabetically; a second click reverses.
//
// Print keeps the report's own order. Every sortable table prints in the order the report
// wrote it (the requirement tables: failures first), whatever order the reader sorted it into
// on screen: each row's place in that order is stamped on it once, at load
// (data-default-order; a page saved after a sort keeps the stamps, so its order can still be
// undone); on beforeprint, which Chromium fires for its print dialog and for
// `--print-to-pdf` alike, the rows go back to that order and the sort marks come off, and on
// afterprint the reader's order and marks return.
(function () {
  "use strict";
  var each = function (list, f) { Array.prototype.forEach.call(list, f); };
  var slice = function (list) { return Array.prototype.slice.call(list); };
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
    var rows = slice(body.rows);
    rows.sort(function (r, s) {
      var a = key(r.cells[column]), b = key(s.cells[column]);
      if (a === "" || b === "") { return compare(a, b); }
      return ascending ? compare(a, b) : compare(b, a);
    });
    rows.forEach(function (r) { body.appendChild(r); });
    each(header.parentNode.cells, function (h) { h.removeAttribute("aria-sort"); });
    header.setAttribute("aria-sort", ascending ? "ascending" : "descending");
  }
  var tables = slice(document.querySelectorAll("table.sortable")).filter(function (table) {
    return table.tHead && table.tBodies.length;
  });
  tables.forEach(function (table) {
    each(table.tBodies[0].rows, function (r, i) {
      if (!r.hasAttribute("data-default-order")) { r.setAttribute("data-default-order", i); }
    });
    each(table.tHead.rows[0].cells, function (header, column) {
      header.title = "Sort by this column";
      header.addEventListener("click", function () { sortBy(table, column, header); });
    });
    table.setAttribute("data-sortable", "ready");
  });
  // The reader's order of each table while the page prints: its rows and sort marks.
  var readers = [];
  window.addEventListener("beforeprint", function () {
    readers = tables.map(function (table) {
      var body = table.tBodies[0], headers = slice(table.tHead.rows[0].cells);
      var saved = {
        body: body,
        rows: slice(body.rows),
        headers: headers,
        marks: headers.map(function (h) { return h.getAttribute("aria-sort"); })
      };
      var place = function (r) { return Number(r.getAttribute("data-default-order")); };
      saved.rows.slice().sort(function (r, s) { return place(r) - place(s); })
        .forEach(function (r) { body.appendChild(r); });
      headers.forEach(function (h) { h.removeAttribute("aria-sort"); });
      return saved;
    });
  });
  window.addEventListener("afterprint", function () {
    readers.forEach(function (saved) {
      saved.rows.forEach(function (r) { saved.body.appendChild(r); });
      saved.headers.forEach(function (h, i) {
        if (saved.marks[i] !== null) { h.setAttribute("aria-sort", saved.marks[i]); }
      });
    });
    readers = [];
  });
})();
// "failures only": hides the rows of the per-case requirement table that met their
// requirement, on screen and in print. A reader who prints with the box ticked asked for the
// failures, so the print has them only, and says so: while the box is ticked a line above the
// table (printed, unlike the box) reads "Showing failures only: N of M rows ...". Unticked,
// as the nightly PDF is printed, every row is there.
(function () {
  "use strict";
  var box = document.getElementById("failures-only");
  var table = document.getElementById("requirement-table");
  if (!box || !table || !table.tBodies.length) { return; }
  box.addEventListener("change", function () {
    var rows = table.tBodies[0].rows, left = 0;
    Array.prototype.forEach.call(rows, function (r) {
      r.hidden = box.checked && r.classList.contains("pass");
      if (r.hidden) { left++; }
    });
    var note = document.getElementById("failures-only-note");
    if (!box.checked) {
      if (note) { note.parentNode.removeChild(note); }
      return;
    }
    if (!note) {
      note = document.createElement("p");
      note.id = "failures-only-note";
      note.className = "filter-note";
      table.parentNode.insertBefore(note, table);
    }
    note.textContent = "Showing failures only: " + (rows.length - left) + " of " + rows.length +
      " rows; the " + left + " that met their requirement are left out (filter \"failures only\" ticked).";
  });
})();
