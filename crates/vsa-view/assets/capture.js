// Records every JavaScript error of the page (uncaught errors, rejected promises, console.error) in the
// visible log box and in document.body.dataset.vsaErrors, so that a reader and a headless browser see them.
(function () {
  "use strict";
  var log = [];
  function note(kind, message) {
    log.push(kind + ": " + message);
    var box = document.getElementById("vsa-log");
    if (box) {
      box.textContent = "The page hit an error:\n" + log.join("\n");
      box.hidden = false;
    }
    document.body.dataset.vsaErrors = String(log.length);
  }
  document.body.dataset.vsaErrors = "0";
  window.addEventListener("error", function (e) {
    note("error", (e.message || String(e.error)) + " (line " + (e.lineno || 0) + ")");
  });
  window.addEventListener("unhandledrejection", function (e) {
    note("unhandled rejection", String(e.reason));
  });
  var consoleError = console.error;
  console.error = function () {
    note("console.error", Array.prototype.map.call(arguments, String).join(" "));
    return consoleError.apply(console, arguments);
  };
  window.vsaNoteError = note;
})();
