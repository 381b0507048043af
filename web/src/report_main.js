// Entry point of the campaign report's bundle (report.html).
import { startReport } from './report_page.js';

performance.mark('cotransport:script-start');
startReport();
