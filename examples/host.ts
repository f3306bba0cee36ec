// Loaded in a frame as `host.html?attack`, the page plays a third party: it tells the first frame of its
// parent page to change the body. The embed must ignore it (the message is not from its host).
if (new URLSearchParams(location.search).has('attack')) {
  window.parent.frames[0]?.postMessage({ type: 'set', parameters: { expression: [0.9] } }, '*');
  document.title = 'sent';
}
