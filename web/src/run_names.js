// Which `?run=` values the viewer opens: a file of the viewer's own folder,
// named as the site names its runs, with no folder, scheme or host. A link
// in a campaign's summary.json or a crafted URL (`run=https://…`, `//host/…`,
// `data:…`, `../x`) could otherwise make the viewer fetch from another site
// or outside its folder; it is refused, with this reason, instead.

// Why `value` is not a run file of this folder, or null when it is one.
export function runNameProblem(value) {
  if (typeof value !== 'string' || value === '') return 'must name a run file of this folder, got nothing';
  // A scheme (https:, data:, javascript:) needs ':', a host or a folder '/' or '\',
  // a query or fragment '?' or '#'; a hidden file or '..' starts with '.'.
  if (/[/\\:?#\u0000-\u001f\u007f]/.test(value) || value.startsWith('.')) {
    return 'must be the name of a run file in this folder (no folder, site or scheme); other places are not opened';
  }
  return null;
}
