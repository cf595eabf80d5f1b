// A small pool of fpt decoding workers (fpt-worker.js). decode(bytes) resolves to the decoded
// tile's arrays (see the worker) or rejects with the decoder's message.
export class FptDecoder {
  constructor(workers = 2) {
    this.workers = [];
    for (let i = 0; i < workers; i++) {
      const worker = new Worker(new URL('./fpt-worker.js', import.meta.url), { type: 'module' });
      worker.onmessage = (event) => this.finish(event.data);
      worker.onerror = (event) => this.failAll(event.message ?? 'fpt worker failed');
      this.workers.push(worker);
    }
    this.pending = new Map();
    this.nextId = 1;
    this.next = 0;
  }

  decode(bytes) {
    const id = this.nextId++;
    const worker = this.workers[this.next++ % this.workers.length];
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      worker.postMessage({ id, bytes }, [bytes]);
    });
  }

  finish(data) {
    const job = this.pending.get(data.id);
    if (!job) return;
    this.pending.delete(data.id);
    if (data.error) job.reject(new Error(`fpt: ${data.error}`));
    else job.resolve(data);
  }

  failAll(message) {
    for (const job of this.pending.values()) job.reject(new Error(message));
    this.pending.clear();
  }

  dispose() {
    for (const worker of this.workers) worker.terminate();
    this.failAll('decoder disposed');
  }
}
