// A byte-bounded least-recently-used cache of decoded tiles. Entries the caller still draws are
// pinned through isPinned(key) and never evicted, so the budget is a target the cache meets as
// soon as the view lets it; onEvict releases an entry's GPU buffers.
export class LruCache {
  constructor({ maxBytes, onEvict = () => {}, isPinned = () => false }) {
    this.maxBytes = maxBytes;
    this.onEvict = onEvict;
    this.isPinned = isPinned;
    this.map = new Map();  // insertion order = recency order, oldest first
    this.bytes = 0;
    this.evictions = 0;
  }

  get size() {
    return this.map.size;
  }

  has(key) {
    return this.map.has(key);
  }

  // The value, marked most recently used.
  get(key) {
    const entry = this.map.get(key);
    if (!entry) return undefined;
    this.map.delete(key);
    this.map.set(key, entry);
    return entry.value;
  }

  // The value without touching its recency.
  peek(key) {
    return this.map.get(key)?.value;
  }

  set(key, value, bytes) {
    this.delete(key);
    this.map.set(key, { value, bytes });
    this.bytes += bytes;
    this.trim();
  }

  delete(key) {
    const entry = this.map.get(key);
    if (!entry) return false;
    this.map.delete(key);
    this.bytes -= entry.bytes;
    this.onEvict(key, entry.value);
    return true;
  }

  // Evicts unpinned entries, oldest first, until the cache is within its budget.
  trim() {
    if (this.bytes <= this.maxBytes) return;
    for (const [key, entry] of this.map) {
      if (this.bytes <= this.maxBytes) break;
      if (this.isPinned(key, entry.value)) continue;
      this.map.delete(key);
      this.bytes -= entry.bytes;
      this.evictions++;
      this.onEvict(key, entry.value);
    }
  }

  clear() {
    for (const [key, entry] of this.map) this.onEvict(key, entry.value);
    this.map.clear();
    this.bytes = 0;
  }

  keys() {
    return this.map.keys();
  }
}
