/**
 * A minimal ZIP writer (stored, no compression; pure: files in, bytes out), so the page can hand over a VTK
 * series (many files) as one download. ZIP's local headers, central directory and end record, CRC-32 per file,
 * UTF-8 names; no ZIP64, so the total must stay under 4 GiB (the page's VTK record is far smaller).
 */

const CRC_TABLE = (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return table;
})();

export function crc32(bytes: Uint8Array): number {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

export function zipFiles(files: { name: string; text: string }[]): Uint8Array {
  const encoder = new TextEncoder();
  const entries = files.map((f) => ({ name: encoder.encode(f.name), data: encoder.encode(f.text) }));
  let size = 22;
  for (const e of entries) size += 30 + e.name.length + e.data.length + 46 + e.name.length;
  if (size > 0xffffffff || entries.length > 0xffff) throw new RangeError('the archive would exceed 4 GiB or 65,535 files');
  const out = new Uint8Array(size);
  const view = new DataView(out.buffer);
  let offset = 0;
  const central: { name: Uint8Array; crc: number; size: number; offset: number }[] = [];
  // DOS date 1980-01-01 00:00: archives are reproducible (no clock in a pure function).
  const time = 0, date = (0 << 9) | (1 << 5) | 1;
  for (const e of entries) {
    const crc = crc32(e.data);
    central.push({ name: e.name, crc, size: e.data.length, offset });
    view.setUint32(offset, 0x04034b50, true);
    view.setUint16(offset + 4, 20, true);
    view.setUint16(offset + 6, 0x0800, true); // UTF-8 names
    view.setUint16(offset + 8, 0, true); // stored
    view.setUint16(offset + 10, time, true);
    view.setUint16(offset + 12, date, true);
    view.setUint32(offset + 14, crc, true);
    view.setUint32(offset + 18, e.data.length, true);
    view.setUint32(offset + 22, e.data.length, true);
    view.setUint16(offset + 26, e.name.length, true);
    view.setUint16(offset + 28, 0, true);
    out.set(e.name, offset + 30);
    out.set(e.data, offset + 30 + e.name.length);
    offset += 30 + e.name.length + e.data.length;
  }
  const centralStart = offset;
  for (const c of central) {
    view.setUint32(offset, 0x02014b50, true);
    view.setUint16(offset + 4, 20, true);
    view.setUint16(offset + 6, 20, true);
    view.setUint16(offset + 8, 0x0800, true);
    view.setUint16(offset + 10, 0, true);
    view.setUint16(offset + 12, time, true);
    view.setUint16(offset + 14, date, true);
    view.setUint32(offset + 16, c.crc, true);
    view.setUint32(offset + 20, c.size, true);
    view.setUint32(offset + 24, c.size, true);
    view.setUint16(offset + 28, c.name.length, true);
    // extra, comment, disk, internal attributes 0; external attributes 0
    view.setUint32(offset + 42, c.offset, true);
    out.set(c.name, offset + 46);
    offset += 46 + c.name.length;
  }
  view.setUint32(offset, 0x06054b50, true);
  view.setUint16(offset + 8, central.length, true);
  view.setUint16(offset + 10, central.length, true);
  view.setUint32(offset + 12, offset - centralStart, true);
  view.setUint32(offset + 16, centralStart, true);
  return out;
}
