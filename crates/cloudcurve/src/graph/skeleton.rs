//! The skeleton of a part of the thin cloud: nodes about `h/2` apart, joined by their EMST
//! with the cloud's loops closed.
