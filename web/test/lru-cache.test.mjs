// The viewer's byte-bounded LRU tile cache (web/src/lru-cache.js).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { LruCache } from '../src/lru-cache.js';

test('evicts the least recently used entries to stay within the byte budget', () => {
  const evicted = [];
  const cache = new LruCache({ maxBytes: 300, onEvict: (key) => evicted.push(key) });
  cache.set('a', 1, 100);
  cache.set('b', 2, 100);
  cache.set('c', 3, 100);
  assert.equal(cache.get('a'), 1);  // a is now the most recent
  cache.set('d', 4, 100);
  assert.deepEqual(evicted, ['b']);
  assert.equal(cache.bytes, 300);
  assert.deepEqual([...cache.keys()], ['c', 'a', 'd']);
  assert.equal(cache.evictions, 1);
});

test('pinned entries stay, even over the budget, and go once unpinned', () => {
  const pinned = new Set(['a', 'b']);
  const cache = new LruCache({ maxBytes: 150, isPinned: (key) => pinned.has(key) });
  cache.set('a', 1, 100);
  cache.set('b', 2, 100);
  assert.equal(cache.size, 2);
  assert.equal(cache.bytes, 200);
  pinned.delete('a');
  cache.trim();
  assert.deepEqual([...cache.keys()], ['b']);
});

test('peek does not change the order; replacing a key releases the old value', () => {
  const evicted = [];
  const cache = new LruCache({ maxBytes: 200, onEvict: (key, value) => evicted.push(`${key}=${value}`) });
  cache.set('a', 1, 100);
  cache.set('b', 2, 100);
  assert.equal(cache.peek('a'), 1);
  cache.set('b', 3, 50);
  assert.deepEqual(evicted, ['b=2']);
  cache.set('c', 4, 100);
  assert.deepEqual(evicted, ['b=2', 'a=1']);  // a was least recent despite the peek
  cache.clear();
  assert.equal(cache.size, 0);
  assert.equal(cache.bytes, 0);
});
