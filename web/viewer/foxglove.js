// SPDX-License-Identifier: BSD-3-Clause
// A Foxglove WebSocket protocol client (foxglove.websocket.v1): subscribes to the advertised
// channels whose topic has a handler and hands each binary Message Data to it. Reconnects when
// the server goes away (a run ended; the next one may start on the same port).

export function connectFoxglove(url, handlers, onStatus) {
  let subscriptions = new Map();  // subscription id -> topic
  const open = () => {
    const ws = new WebSocket(url, ['foxglove.websocket.v1']);
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => onStatus('connected');
    ws.onclose = () => {
      subscriptions = new Map();
      onStatus('disconnected: retrying');
      setTimeout(open, 1000);
    };
    ws.onmessage = (event) => {
      if (typeof event.data === 'string') {
        const message = JSON.parse(event.data);
        if (message.op === 'serverInfo') onStatus('connected to ' + message.name);
        if (message.op === 'advertise') {
          const wanted = [];
          for (const channel of message.channels) {
            if (!(channel.topic in handlers)) continue;
            const id = subscriptions.size + 1;
            subscriptions.set(id, channel.topic);
            wanted.push({ id, channelId: channel.id });
          }
          ws.send(JSON.stringify({ op: 'subscribe', subscriptions: wanted }));
        }
        if (message.op === 'status') onStatus('server: ' + message.message);
        return;
      }
      const view = new DataView(event.data);
      if (view.byteLength < 13 || view.getUint8(0) !== 0x01) return;  // only Message Data is used
      const topic = subscriptions.get(view.getUint32(1, true));
      if (topic === undefined) return;
      handlers[topic](new Uint8Array(event.data, 13));
    };
  };
  open();
}
