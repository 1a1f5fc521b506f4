/** Handing a file to the user: a Blob behind an object URL and a download link (nothing leaves the machine). */

export function download(name: string, data: Blob | string | Uint8Array, type = 'text/plain'): void {
  const blob = data instanceof Blob ? data : new Blob([data as BlobPart], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  // The click has started the download synchronously; the URL is freed on the next task.
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A file name from a scene name: letters, digits, dashes. */
export function fileStem(name: string): string {
  return name.trim().toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '').slice(0, 60) || 'scene';
}
