// Writes docs/model-diagram.svg: the page's model diagram (www/js/diagram.js) as a file with
// its own colours (light and dark). tests/e2e/diagram.test.mjs checks that it is up to date.
import { writeFileSync } from 'node:fs';
import { diagramSvg } from '../www/js/diagram.js';

const root = new URL('../', import.meta.url).pathname;
writeFileSync(`${root}docs/model-diagram.svg`, `${diagramSvg({ standalone: true })}\n`);
console.log('docs/model-diagram.svg written');
