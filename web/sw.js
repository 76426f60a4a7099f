// gfxlab's service worker: after one visit the page starts without a
// network. Each build has its own cache (scripts/web writes the build's
// hash below, so a new build is a new worker): the new worker fetches the
// new build's files when it installs and drops the old caches when it takes
// over. Requests go to the network first, so a page online always gets the
// files being served; the cache answers when the network does not.
const BUILD = "__BUILD__";
const CACHE = `gfxlab-${BUILD}`;
const FILES = [
  "./",
  "./index.html",
  "./gfxlab.js",
  "./gfxlab_bg.wasm",
  "./manifest.webmanifest",
  "./icon-192.png",
  "./icon-512.png",
];

self.addEventListener("install", (event) => {
  event.waitUntil(
    caches
      .open(CACHE)
      .then((cache) => cache.addAll(FILES))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener("activate", (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((names) =>
        Promise.all(
          names.filter((n) => n.startsWith("gfxlab-") && n !== CACHE).map((n) => caches.delete(n)),
        ),
      )
      .then(() => self.clients.claim()),
  );
});

self.addEventListener("fetch", (event) => {
  const request = event.request;
  if (request.method !== "GET" || new URL(request.url).origin !== self.location.origin) {
    return;
  }
  event.respondWith(
    fetch(request)
      .then((response) => {
        if (response.ok) {
          const copy = response.clone();
          caches.open(CACHE).then((cache) => cache.put(request, copy));
        }
        return response;
      })
      // Offline: the cached file; a link's address (`index.html#…`) is
      // the page itself.
      .catch(() =>
        caches
          .match(request, { ignoreSearch: true })
          .then((cached) => cached || caches.match("./index.html")),
      ),
  );
});
