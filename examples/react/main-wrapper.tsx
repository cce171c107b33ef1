// Entry of the wrapper example (React 18 or 19): registers the elements, renders <AppWrapper>.
import 'truesize-tryon/define';
import { StrictMode } from 'react';
import { createRoot } from 'react-dom/client';
import { AppWrapper } from './AppWrapper.js';
import { GLASSES, pageOptions } from './spec.js';

createRoot(document.getElementById('root')!).render(
  <StrictMode>
    <AppWrapper product={GLASSES} {...pageOptions()} />
  </StrictMode>,
);
