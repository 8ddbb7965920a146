// The console's WebSocket, in a worker: messages are timed when they arrive, not when the
// page's main thread (busy drawing) gets to them, so the input -> state round trip measured
// here is the system's (network, server, 1 kHz loop), not the renderer's.
let ws = null;
const sent = new Map();
self.onmessage = (e) => {
  const m = e.data;
  if (m.cmd === 'connect') {
    ws = new WebSocket(m.url);
    ws.onopen = () => self.postMessage({ event: 'open' });
    ws.onclose = () => self.postMessage({ event: 'close' });
    ws.onmessage = (ev) => {
      const now = performance.now();
      const msg = JSON.parse(ev.data);
      let rtt = null;
      if (msg.type === 'state' && sent.has(msg.seq)) {
        rtt = now - sent.get(msg.seq);
        for (const k of sent.keys()) if (k <= msg.seq) sent.delete(k);
      }
      self.postMessage({ event: 'message', msg, rtt, at: now });
    };
  } else if (m.cmd === 'send' && ws && ws.readyState === 1) {
    if (m.msg.type === 'input') {
      sent.set(m.msg.seq, performance.now());
      if (sent.size > 500) sent.delete(sent.keys().next().value);
    }
    ws.send(JSON.stringify(m.msg));
  }
};
