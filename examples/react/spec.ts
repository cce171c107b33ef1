// The product of the React examples: glasses in two sizes (docs/items/glasses.md).
import type { TryOnProductSpec } from 'truesize-tryon/react';

export const GLASSES: TryOnProductSpec = {
  type: 'glasses',
  id: 'round-tortoise',
  name: 'Round, tortoise',
  sizes: [
    { id: '50', label: '50-20', lensWidth: 50, bridgeWidth: 20, templeLength: 140, frameWidth: 132, lensHeight: 44 },
    { id: '54', label: '54-20', lensWidth: 54, bridgeWidth: 20, templeLength: 145, frameWidth: 140, lensHeight: 46 },
  ],
};

/** The example page's options from its URL: ?photo=<image to try on instead of the camera>&assets=<asset-base>. */
export function pageOptions(): { photo: string | null; assetBase: string | null } {
  const q = new URLSearchParams(location.search);
  return { photo: q.get('photo'), assetBase: q.get('assets') };
}
