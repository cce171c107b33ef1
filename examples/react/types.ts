// The SDK types the examples use.
export type { TryOnFitDetail } from 'truesize-tryon';
export type { TryOnProductSpec, TryOnViewerElement } from 'truesize-tryon/react';
