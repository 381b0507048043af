// Entry point of the viewer bundle: each page says which it is on <body data-page>.
import { startViewer } from './viewer.js';
import { startIndex } from './index_page.js';

performance.mark('cotransport:script-start');
if (document.body.dataset.page === 'index') startIndex();
else startViewer();
