/* TrueSize Try-On theme app block loader (blocks/tryon.liquid's "javascript": one deferred classic script
 * per page). It downloads nothing by itself: when the shopper taps "Try on" it adds the SDK's classic build
 * (the block's data-sdk-src: the extension's asset, or the merchant's URL) as a <script>, waits for
 * <tryon-viewer>, shows it and mounts the product's spec (the metafield's JSON, in the block). The SDK
 * finds its workers beside that script, on the CDN too. Kept small: Shopify asks app blocks for at most
 * about 10 KB of compressed JavaScript (test/browser/shopify-block.test.js checks the gzip size). */
(function () {
  'use strict';
  var BLOCK = '[data-truesize-tryon]';
  var loading = {};

  /** Loads the SDK script once per URL; resolves when <tryon-viewer> is defined. */
  function loadSdk(src) {
    if (window.customElements.get('tryon-viewer')) return Promise.resolve();
    if (!loading[src]) {
      loading[src] = new Promise(function (resolve, reject) {
        var script = document.createElement('script');
        script.src = src;
        script.async = true;
        script.onload = resolve;
        script.onerror = function () {
          delete loading[src];
          script.remove();
          reject(new Error('TrueSize Try-On: could not load ' + src));
        };
        document.head.appendChild(script);
      }).then(function () {
        return window.customElements.whenDefined('tryon-viewer');
      });
    }
    return loading[src];
  }

  function specOf(root) {
    var spec = JSON.parse(root.querySelector('[data-truesize-tryon-spec]').textContent);
    // The metafield may hold the JSON as a string (a single-line text metafield): accept both.
    if (typeof spec === 'string') spec = JSON.parse(spec);
    var size = root.getAttribute('data-default-size');
    if (size) {
      var known = (spec.sizes || []).some(function (s) { return String(s.id) === size; });
      if (known) spec.defaultSize = size;
      else console.warn('TrueSize Try-On: default size "' + size + '" is not a size of ' + spec.id + '; using the spec\'s');
    }
    return spec;
  }

  function open(root) {
    var button = root.querySelector('[data-truesize-tryon-open]');
    var status = root.querySelector('[data-truesize-tryon-status]');
    var failed = root.querySelector('[data-truesize-tryon-error]');
    var viewer = root.querySelector('tryon-viewer');
    var picker = root.querySelector('tryon-size-picker');
    if (root.hasAttribute('data-open')) {
      // A second tap closes the viewer (and its camera); the next tap opens it again.
      root.removeAttribute('data-open');
      viewer.hidden = true;
      if (picker) picker.hidden = true;
      button.setAttribute('aria-expanded', 'false');
      if (viewer.stop) viewer.stop();
      return Promise.resolve();
    }
    button.disabled = true;
    status.hidden = false;
    failed.hidden = true;
    return loadSdk(root.getAttribute('data-sdk-src'))
      .then(function () {
        viewer.hidden = false;
        if (picker) picker.hidden = false;
        root.setAttribute('data-open', '');
        button.setAttribute('aria-expanded', 'true');
        // A rejected mount is shown on the viewer itself (its error overlay) and as a tryon-error event.
        return viewer.product ? viewer.start() : viewer.mount(specOf(root));
      })
      .catch(function (error) {
        // The SDK did not load: say so here. A failed mount is on the (shown) viewer's own error overlay.
        failed.hidden = !viewer.hidden;
        console.error('TrueSize Try-On:', error && (error.code || ''), error && error.message);
      })
      .then(function () {
        status.hidden = true;
        button.disabled = false;
      });
  }

  function init(root) {
    if (root.__truesizeTryon) return;
    root.__truesizeTryon = true;
    var button = root.querySelector('[data-truesize-tryon-open]');
    if (button) button.addEventListener('click', function () { open(root); });
  }

  function scan(scope) {
    var roots = scope.querySelectorAll(BLOCK);
    for (var i = 0; i < roots.length; i++) init(roots[i]);
  }

  scan(document);
  // The theme editor re-renders sections and blocks in place: bind the new ones.
  document.addEventListener('shopify:section:load', function (e) { scan(e.target); });
  document.addEventListener('shopify:block:select', function (e) { scan(e.target.parentNode || document); });
})();
