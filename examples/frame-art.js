// A small front-view drawing of a frame from its spec (shape, colour, size), for the shop's product cards.
// Drawn to scale: 1 SVG unit = 1 mm, so the S, M and L drawings differ the way the real frames do.

const NS = 'http://www.w3.org/2000/svg';

function lensPath(shape, cx, cy, w, h, mirror) {
  const x0 = cx - w / 2, x1 = cx + w / 2, y0 = cy - h / 2, y1 = cy + h / 2;
  if (shape === 'round') {
    const r = Math.min(w, h) / 2;
    return `M ${cx - r} ${cy} a ${r} ${r} 0 1 0 ${2 * r} 0 a ${r} ${r} 0 1 0 ${-2 * r} 0 Z`;
  }
  if (shape === 'aviator') {
    // Teardrop: flat-ish top, deep outer-lower bulge. `mirror` flips for the left lens.
    const s = mirror ? -1 : 1;
    const inner = cx - s * w / 2, outer = cx + s * w / 2;
    return `M ${inner} ${y0 + h * 0.12} C ${inner} ${y0 - h * 0.02}, ${outer} ${y0 - h * 0.06}, ${outer} ${y0 + h * 0.2}
      C ${outer} ${y1 - h * 0.05}, ${cx + s * w * 0.1} ${y1 + h * 0.02}, ${cx - s * w * 0.2} ${y1 - h * 0.12}
      C ${inner - s * w * 0.02} ${y1 - h * 0.35}, ${inner} ${y0 + h * 0.45}, ${inner} ${y0 + h * 0.12} Z`;
  }
  const r = Math.min(w, h) * 0.18;
  return `M ${x0 + r} ${y0} H ${x1 - r} Q ${x1} ${y0} ${x1} ${y0 + r} V ${y1 - r} Q ${x1} ${y1} ${x1 - r} ${y1}
    H ${x0 + r} Q ${x0} ${y1} ${x0} ${y1 - r} V ${y0 + r} Q ${x0} ${y0} ${x0 + r} ${y0} Z`;
}

/**
 * An <svg> of the frame front. `scaleTo` (mm) fixes the drawing's width so sizes compare at true ratio.
 * @param {Record<string, any>} product
 * @param {Record<string, any>} size
 */
export function frameSvg(product, size, { scaleTo = 150, title } = {}) {
  const f = product.frame ?? {};
  const shape = f.shape ?? 'rectangle';
  const color = f.color ?? '#1b1b1b';
  const lens = f.lensColor ?? '#6b7f8f';
  const opacity = Math.max(0.08, f.lensOpacity ?? 0.18);
  const rim = Math.max(1.6, f.rimWidth ?? 2.6);
  const w = size.lensWidth, h = size.lensHeight, b = size.bridgeWidth;
  const half = size.frameWidth / 2;
  const cy = 30;
  const right = -(b / 2 + w / 2), left = b / 2 + w / 2;
  const svg = document.createElementNS(NS, 'svg');
  svg.setAttribute('viewBox', `${-scaleTo / 2} 0 ${scaleTo} 60`);
  svg.setAttribute('role', 'img');
  svg.setAttribute('aria-label', title ?? `${product.name}, ${shape} frame`);
  const topY = cy - h / 2 + (shape === 'aviator' ? 2 : 0);
  svg.innerHTML = `
    <path d="${lensPath(shape, right, cy, w, h, false)}" fill="${lens}" fill-opacity="${opacity}" stroke="${color}" stroke-width="${rim}" />
    <path d="${lensPath(shape, left, cy, w, h, true)}" fill="${lens}" fill-opacity="${opacity}" stroke="${color}" stroke-width="${rim}" />
    <path d="M ${-b / 2 - 1} ${topY + 6} Q 0 ${topY + (shape === 'round' ? 2 : 4)} ${b / 2 + 1} ${topY + 6}" fill="none" stroke="${color}" stroke-width="${rim}" stroke-linecap="round" />
    ${shape === 'aviator' ? `<path d="M ${-b / 2 - 2} ${topY} H ${b / 2 + 2}" stroke="${color}" stroke-width="${rim * 0.8}" />` : ''}
    <path d="M ${right - w / 2} ${topY + 4} H ${-half}" stroke="${color}" stroke-width="${rim + 1}" stroke-linecap="round" />
    <path d="M ${left + w / 2} ${topY + 4} H ${half}" stroke="${color}" stroke-width="${rim + 1}" stroke-linecap="round" />`;
  return svg;
}
