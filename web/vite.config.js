// Builds the viewer into web/dist with relative asset paths, so planet-server --web-root
// web/dist serves it at / (or any folder does). three's DRACOLoader names its decoder files
// (draco_wasm_wrapper.js, draco_decoder.wasm) with new URL(…, import.meta.url), so Vite copies
// them from the npm package into dist/assets: nothing comes from a CDN and the viewer works
// offline. `npm run dev` proxies the API to a planet-server on port 8080.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1024 },
  worker: { format: 'es' },
  server: { proxy: { '/v1': 'http://127.0.0.1:8080' } },
});
