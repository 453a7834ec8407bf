// Writes docs/model-diagram.svg: the page's model diagram (www/js/diagram.js) as a file with
// its own colours (light and dark). tests/e2e/diagram.test.mjs checks that it is up to date.
import { writeFileSync } from 'node:fs';
import { diagramSvg } from '../www/js/diagram.js';

// The colours of the file (the page's come from its style sheet), light and dark.
export const STYLE = `<style>
.line{fill:none;stroke:#444;stroke-width:1.4}.label{font:13px system-ui,sans-serif;fill:#222}.sub{font-size:10px}
.rail-fill{fill:#c0392b}.sleeper-fill{fill:#1f5fbf}.ballast-fill{fill:#8fbc8f}.ground{stroke:#666;fill:none}.what{font:12px system-ui,sans-serif;fill:#555}
@media (prefers-color-scheme: dark){.line{stroke:#ccc}.label{fill:#eee}.what{fill:#bbb}.ground{stroke:#aaa}}
</style>`;

const root = new URL('../', import.meta.url).pathname;
if (process.argv[1] === new URL(import.meta.url).pathname) {
  writeFileSync(`${root}docs/model-diagram.svg`, `${diagramSvg({ style: STYLE })}\n`);
  console.log('docs/model-diagram.svg written');
}
