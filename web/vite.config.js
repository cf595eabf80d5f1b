// Builds the viewer (index.html) and the CesiumJS page (cesium/index.html) into web/dist with
// relative asset paths, so planet-server --web-root web/dist serves them at / and /cesium/ (or
// any folder does). three's DRACOLoader names its decoder files (draco_wasm_wrapper.js,
// draco_decoder.wasm) with new URL(…, import.meta.url), so Vite copies them from the npm package
// into dist/assets. CesiumJS is the npm package's prebuilt ES module (Build/Cesium/index.js),
// kept out of the bundle (rebundling its 4.5 MB takes minutes) and copied with the workers,
// decoders and assets it loads from CESIUM_BASE_URL into dist/cesium/lib by copyCesium. Nothing
// comes from a CDN and both pages work offline. `npm run dev` proxies the API to a planet-server
// on port 8080.
import { cpSync, createReadStream, existsSync, statSync } from 'node:fs';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const cesiumBuild = fileURLToPath(new URL('./node_modules/cesium/Build/Cesium', import.meta.url));
const cesiumRuntime = ['index.js', 'Workers', 'ThirdParty', 'Assets', 'Widgets'];
const mediaTypes = { '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.wasm': 'application/wasm' };

// Cesium's runtime files at cesium/lib/: copied into the build, served from node_modules in dev.
function copyCesium() {
  return {
    name: 'copy-cesium',
    writeBundle(options) {
      for (const name of cesiumRuntime) {
        cpSync(join(cesiumBuild, name), join(options.dir, 'cesium', 'lib', name), { recursive: true });
      }
    },
    configureServer(server) {
      server.middlewares.use('/cesium/lib/', (request, response, next) => {
        const file = normalize(join(cesiumBuild, decodeURIComponent(request.url.split('?')[0])));
        if (!file.startsWith(cesiumBuild) || !existsSync(file) || !statSync(file).isFile()) return next();
        response.setHeader('Content-Type', mediaTypes[extname(file)] ?? 'application/octet-stream');
        createReadStream(file).pipe(response);
      });
    },
  };
}

export default defineConfig(({ command }) => ({
  base: './',
  // `cesium` is the npm package's prebuilt ES module: served from node_modules in dev, imported
  // from cesium/lib/ (relative to the bundle's assets/) in the build.
  resolve: command === 'serve' ? { alias: { cesium: join(cesiumBuild, 'index.js') } } : {},
  plugins: [copyCesium()],
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1024,
    rollupOptions: {
      external: ['cesium'],
      output: { paths: { cesium: '../cesium/lib/index.js' } },
      input: {
        viewer: fileURLToPath(new URL('./index.html', import.meta.url)),
        cesium: fileURLToPath(new URL('./cesium/index.html', import.meta.url)),
      },
    },
  },
  worker: { format: 'es' },
  server: { proxy: { '/v1': 'http://127.0.0.1:8080' } },
}));
