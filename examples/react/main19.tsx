// Entry of the React 19 example (the custom element in JSX): registers the elements before the first
// render, so React 19 sees the element's properties, and renders <App19>.
import 'truesize-tryon/define';
import { StrictMode } from 'react';
import { createRoot } from 'react-dom/client';
import { App19 } from './App19.js';
import { GLASSES, pageOptions } from './spec.js';

createRoot(document.getElementById('root')!).render(
  <StrictMode>
    <App19 product={GLASSES} {...pageOptions()} />
  </StrictMode>,
);
